import { describe, expect, it } from "vitest";
import type { Vec3 } from "../api/client";
import fixture from "./bim_report.fixture.json?raw";
import { applyTransform, DEVIATION_BANDS, EXTRA_COLOR, invertRigid, MISSING_COLOR, parseBimReport } from "./bim_report";
import { componentCentre, componentSolid } from "./bim_solids";

const report = parseBimReport(fixture);
const origin: Vec3 = [500000, 4000000, 100];
const local = (g: Vec3): Vec3 => [g[0] - origin[0], g[1] - origin[1], g[2] - origin[2]];
// Within a micrometre (the fixture's global coordinates minus the origin are not exact in binary).
const close = (got: Vec3, want: Vec3) => got.forEach((v, a) => expect(Math.abs(v - want[a])).toBeLessThan(1e-6));

describe("componentSolid", () => {
  it("draws round segments as cylinders, rectangular ones as boxes, fittings as spheres, relative to the origin", () => {
    const [pipe, elbow, duct] = report.components;
    const p = componentSolid(pipe, local);
    expect(p).toMatchObject({ solid: { kind: "cylinder", radius: 0.0445 }, color: DEVIATION_BANDS[0].color, wireframe: false });
    if (p.solid.kind === "cylinder") {
      close(p.solid.start, [1, 2.004, 3.1]);
      close(p.solid.end, [5, 2.004, 3.1]);
    }
    const e = componentSolid(elbow, local);
    expect(e.solid.kind).toBe("sphere");
    if (e.solid.kind === "sphere") {
      expect(e.solid.centre[0]).toBeCloseTo(5.031, 9);
      expect(e.solid.radius).toBeCloseTo(0.0445 * 1.25, 9);
    }
    expect(componentSolid(duct, local).solid).toMatchObject({ kind: "box", width: 0.6, height: 0.3 });
  });

  it("draws a missing component as a grey wireframe at its design place and an extra one in magenta", () => {
    const missing = componentSolid(report.components[5], local);
    expect(missing).toMatchObject({ color: MISSING_COLOR, wireframe: true, solid: { kind: "box", width: 0.4, height: 0.25 } });
    if (missing.solid.kind === "box") close(missing.solid.start, [6, 7, 3.5]);
    const extra = componentSolid(report.components[6], local);
    expect(extra).toMatchObject({ color: EXTRA_COLOR, wireframe: false, solid: { kind: "cylinder", radius: 0.025 } });
    close(componentCentre(report.components[6], local), [7.75, 1, 2.6]);
  });

  it("goes through the inverse registration onto the scan, to the millimetre", () => {
    const designToScan = invertRigid(report.scanToDesign);
    const toScanLocal = (g: Vec3) => local(applyTransform(designToScan, g));
    const s = componentSolid(report.components[0], toScanLocal).solid;
    if (s.kind !== "cylinder") throw new Error("not a cylinder");
    // The scan point that registers onto the design start.
    const scanStart = applyTransform(designToScan, [500001.0, 4000002.004, 103.1]);
    expect(applyTransform(report.scanToDesign, scanStart)[1]).toBeCloseTo(4000002.004, 6);
    for (let a = 0; a < 3; a++) expect(Math.abs(s.start[a] - (scanStart[a] - origin[a]))).toBeLessThan(1e-6);
  });
});
