import { describe, expect, it } from "vitest";
import { MAX_PICKS_PER_OBJECT, PickGroups, toGlobal, type Pick } from "./pick_groups";

const origin: [number, number, number] = [500000, 4000000, 100];
const pick = (x: number, y = 0, z = 0): Pick => ({ local: [x, y, z], global: toGlobal(origin, [x, y, z]) });

describe("PickGroups", () => {
  it("puts picks into the active object and starts a new one on request", () => {
    const g = new PickGroups();
    g.addPipePick(pick(1));
    g.addPipePick(pick(2));
    g.newObject();
    g.addPipePick(pick(3));
    expect(g.objects.map((o) => [o.id, o.picks.length])).toEqual([["P1", 2], ["P2", 1]]);
    expect(g.activeId).toBe("P2");
    expect(g.fitPipesObjects()).toEqual([
      { id: "P1", picks: [[500001, 4000000, 100], [500002, 4000000, 100]] },
      { id: "P2", picks: [[500003, 4000000, 100]] },
    ]);
  });

  it("keeps georeferenced picks to well under a millimetre", () => {
    const p = pick(1.2345678, -2.5, 3.0001);
    expect(p.global[0] - 500001.2345678).toBeCloseTo(0, 9);
    expect(p.global[1]).toBe(3999997.5);
  });

  it("reuses an empty active object and numbers new ones with the lowest free id", () => {
    const g = new PickGroups();
    const a = g.newObject();
    expect(g.newObject()).toBe(a); // still empty: no P2 left behind
    g.addPipePick(pick(1));
    g.newObject();
    g.addPipePick(pick(2));
    g.newObject();
    g.addPipePick(pick(3));
    g.removeObject("P2");
    g.newObject();
    expect(g.objects.map((o) => o.id)).toEqual(["P1", "P3", "P2"]);
  });

  it("picking again selects an object and undo removes its last pick", () => {
    const g = new PickGroups();
    g.addPipePick(pick(1));
    g.newObject();
    g.addPipePick(pick(2));
    g.setActive("P1");
    g.addPipePick(pick(4));
    g.undo();
    g.undo();
    expect(g.objects[0].picks).toHaveLength(0);
    expect(g.objects[1].picks).toHaveLength(1);
    expect(() => g.setActive("P9")).toThrow("no object P9");
  });

  it("refuses the 101st pick of one object (the server's limit)", () => {
    const g = new PickGroups();
    for (let i = 0; i < MAX_PICKS_PER_OBJECT; i++) g.addPipePick(pick(i));
    expect(() => g.addPipePick(pick(0))).toThrow(/already has 100 picks/);
  });

  it("fit_pipes needs a pick, measure needs both seeds, and says which is missing", () => {
    const g = new PickGroups();
    g.newObject();
    expect(() => g.fitPipesObjects()).toThrow("pick at least one point on a pipe first");
    g.setSeed("ground", pick(0, 0, -1));
    expect(() => g.measureSeeds()).toThrow("missing: component");
    g.setSeed("component", pick(1, 1, 1));
    expect(g.measureSeeds()).toEqual({ ground: [500000, 4000000, 99], component: [500001, 4000001, 101] });
  });

  it("tells listeners about every change and clears everything", () => {
    const g = new PickGroups();
    let changes = 0;
    g.onChange(() => changes++);
    g.addPipePick(pick(1)); // new object + pick
    g.setSeed("ground", pick(2));
    g.clear();
    expect(changes).toBe(4);
    expect(g.objects).toHaveLength(0);
    expect(g.seed("ground")).toBeUndefined();
  });
});
