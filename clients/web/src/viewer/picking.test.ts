import * as THREE from "three";
import { describe, expect, it } from "vitest";
import { pickPoint, projectToScreen } from "./picking";

// A camera at (0, -10, 0) looking at the origin, z up, 800 x 600 px.
function camera(): Float32Array {
  const c = new THREE.PerspectiveCamera(50, 800 / 600, 0.1, 100);
  c.up.set(0, 0, 1);
  c.position.set(0, -10, 0);
  c.lookAt(0, 0, 0);
  c.updateMatrixWorld();
  return Float32Array.from(new THREE.Matrix4().multiplyMatrices(c.projectionMatrix, c.matrixWorldInverse).elements);
}

describe("pickPoint", () => {
  const vp = camera();
  it("projects the look-at point to the centre", () => {
    const centre = projectToScreen(vp, 800, 600, [0, 0, 0])!;
    expect(centre.x).toBeCloseTo(400, 6);
    expect(centre.y).toBeCloseTo(300, 6);
    expect(projectToScreen(vp, 800, 600, [0, -20, 0])).toBeNull(); // behind the camera
  });

  it("takes the front-most point within the tolerance", () => {
    // Two points on the same line of sight: the nearer (y = -1) wins; a third off to the side is out of tolerance.
    const positions = new Float32Array([0, 2, 0, 0, -1, 0, 1, 0, 0]);
    const hit = pickPoint([{ positions, count: 3 }], vp, 800, 600, 402, 299, 8);
    expect(hit?.index).toBe(1);
    expect(hit?.local).toEqual([0, -1, 0]);
    expect(hit!.screenDistance).toBeLessThan(3);
  });

  it("misses when nothing lies within the tolerance, and finds points in later layers", () => {
    const a = { positions: new Float32Array([3, 0, 0]), count: 1 };
    const b = { positions: new Float32Array([0, 0, 0.05]), count: 1 };
    expect(pickPoint([a], vp, 800, 600, 400, 300, 8)).toBeNull();
    const hit = pickPoint([a, b], vp, 800, 600, 400, 300, 8);
    expect(hit?.layer).toBe(1);
  });

  it("prefers the point nearer the click among points of one surface", () => {
    const positions = new Float32Array([0.02, 0, 0, 0.001, 0, 0]); // same depth, 0.02 m vs 0.001 m off centre
    const hit = pickPoint([{ positions, count: 2 }], vp, 800, 600, 400, 300, 8);
    expect(hit?.index).toBe(1);
  });
});
