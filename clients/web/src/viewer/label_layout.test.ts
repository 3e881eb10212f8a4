import { describe, expect, it } from "vitest";
import { layoutLabels, type LabelBox } from "./label_layout";

const view = { width: 800, height: 600 };

function overlaps(a: LabelBox, b: LabelBox): boolean {
  return a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
}

describe("layoutLabels", () => {
  it("leaves labels that do not touch where they are", () => {
    const boxes = [{ x: 10, y: 10, width: 100, height: 20 }, { x: 300, y: 200, width: 120, height: 20 }];
    expect(layoutLabels(boxes, view)).toEqual([{ x: 10, y: 10, moved: false }, { x: 300, y: 200, moved: false }]);
  });

  it("moves the second of two labels of close pipes clear of the first, by one slot", () => {
    // Two cylinders' labels 6 px apart vertically, overlapping horizontally.
    const boxes = [{ x: 200, y: 300, width: 180, height: 22 }, { x: 230, y: 306, width: 180, height: 22 }];
    const placed = layoutLabels(boxes, view);
    expect(placed[0]).toEqual({ x: 200, y: 300, moved: false });
    expect(placed[1].moved).toBe(true);
    expect(placed[1].x).toBe(230);
    // One slot up (281..303) still touches the first label (300..322): one slot down.
    expect(placed[1].y).toBe(306 + 25);
    expect(overlaps({ ...boxes[0], ...placed[0] }, { ...boxes[1], ...placed[1] })).toBe(false);
  });

  it("stacks a cluster of many labels without any overlap", () => {
    const boxes = Array.from({ length: 8 }, (_, i) => ({ x: 400 + i, y: 300 + 2 * i, width: 150, height: 20 }));
    const placed = layoutLabels(boxes, view);
    for (let i = 0; i < boxes.length; i++) {
      for (let j = i + 1; j < boxes.length; j++) {
        expect(overlaps({ ...boxes[i], ...placed[i] }, { ...boxes[j], ...placed[j] }), `${i} and ${j}`).toBe(false);
      }
    }
    // Every label stays near its anchor: within the ladder of 6 slots each way.
    placed.forEach((p, i) => expect(Math.abs(p.y - boxes[i].y)).toBeLessThanOrEqual(6 * 23));
  });

  it("keeps labels inside the view", () => {
    const placed = layoutLabels([{ x: 780, y: -10, width: 100, height: 20 }, { x: 790, y: 0, width: 100, height: 20 }], view);
    for (const p of placed) {
      expect(p.x).toBeGreaterThanOrEqual(0);
      expect(p.x + 100).toBeLessThanOrEqual(800);
      expect(p.y).toBeGreaterThanOrEqual(0);
    }
    expect(placed[1].y).toBeGreaterThanOrEqual(20);  // pushed down, since up is outside
  });

  it("takes the least covered slot when the ladder is full, and handles no labels", () => {
    const wall = Array.from({ length: 30 }, (_, i) => ({ x: 0, y: i * 20, width: 800, height: 20 }));
    const placed = layoutLabels([...wall, { x: 100, y: 290, width: 50, height: 20 }], view, { gap: 0 });
    expect(placed).toHaveLength(31);
    expect(Number.isFinite(placed[30].y)).toBe(true);
    expect(layoutLabels([], view)).toEqual([]);
  });
});
