import { describe, expect, it } from "vitest";
import fixture from "./bim_report.fixture.json?raw";
import {
  applyTransform, componentColor, DEVIATION_BANDS, deviationColor, deviationMm, deviationText, drawnGeometry, EXTRA_COLOR,
  geometryLines, invertRigid, MISSING_COLOR, parseBimReport, sortComponents, typeLabel,
} from "./bim_report";

const [GREEN, YELLOW, ORANGE, RED] = DEVIATION_BANDS.map((b) => b.color);

describe("parseBimReport", () => {
  it("reads every component with its geometry, status and deviation", () => {
    const r = parseBimReport(fixture);
    expect(r.designFile).toBe("level3-mep.ifc");
    expect(r.components).toHaveLength(7);
    expect(r.summary).toEqual({ confirmed: 2, corrected: 3, missing: 1, extra: 1, meanDeviation: 0.0554, maxDeviation: 0.182 });
    const pipe = r.components[0];
    expect(pipe).toMatchObject({ guid: "2O2Fr$t4X7Zf8NOew3FLOH", type: "pipe_segment", status: "confirmed", deviation: 0.004, fitting: null, name: "HW supply 1" });
    expect(pipe.asBuilt).toEqual({ kind: "segment", start: [500001.0, 4000002.004, 103.1], end: [500005.0, 4000002.004, 103.1], length: 4.0, section: { shape: "round", radius: 0.0445 } });
    const elbow = r.components[1];
    expect(elbow.fitting).toBe("elbow");
    expect(elbow.asBuilt).toEqual({ kind: "fitting", centre: [500005.031, 4000002.0, 103.1], section: { shape: "round", radius: 0.0445 } });
    expect(r.components[2].design!.section).toEqual({ shape: "rectangular", width: 0.6, height: 0.3 });
    expect(r.components[3]).toMatchObject({ inferred: true, sizeDiffers: true, corrections: 1, confidence: 0.64 });
    expect(r.classes.map((c) => c.name)).toEqual(["other", "pipe", "duct", "elbow", "tee", "reducer", "structure"]);
    expect(r.classes[6].points).toBe(518212);
  });

  it("draws a missing component at its design position and an extra one from the scan", () => {
    const r = parseBimReport(fixture);
    const missing = r.components.find((c) => c.status === "missing")!;
    expect(missing.asBuilt).toBeNull();
    expect(missing.deviation).toBeNull();
    expect(drawnGeometry(missing)).toBe(missing.design);
    const extra = r.components.find((c) => c.status === "extra")!;
    expect(extra.design).toBeNull();
    expect(extra.deviation).toBeNull();  // the writer's 0 means nothing without a design
    expect(drawnGeometry(extra)).toBe(extra.asBuilt);
    expect(geometryLines(extra.design)).toEqual(["—"]);
    expect(geometryLines(missing.design)).toEqual(["start 500006.000, 4000007.000, 103.500", "end 500006.000, 4000010.000, 103.500", "3.000 m · 400 × 250 mm"]);
    expect(typeLabel(missing)).toBe("duct");
    expect(typeLabel(r.components[4])).toBe("pipe tee");
  });

  it("names a malformed member and refuses what is not a bim_update report", () => {
    expect(() => parseBimReport(JSON.stringify({ pipes: [] }))).toThrow("not a bim_update report");
    const json = JSON.parse(fixture);
    json.components[2].as_built.end = [1, 2];
    expect(() => parseBimReport(JSON.stringify(json))).toThrow("components[2].as_built.end is not [x, y, z]");
    const status = JSON.parse(fixture);
    status.components[0].status = "moved";
    expect(() => parseBimReport(JSON.stringify(status))).toThrow("components[0].status is not one of");
    const empty = JSON.parse(fixture);
    empty.components[5].design = null;
    expect(() => parseBimReport(JSON.stringify(empty))).toThrow("components[5] has neither design nor as_built");
    const matrix = JSON.parse(fixture);
    matrix.registration.scan_to_design.pop();
    expect(() => parseBimReport(JSON.stringify(matrix))).toThrow("scan_to_design is not 4x4");
    const units = JSON.parse(fixture);
    units.units = "mm";
    expect(() => parseBimReport(JSON.stringify(units))).toThrow("units mm");
  });
});

describe("deviation colours", () => {
  it("bands at 10, 50 and 150 mm; missing grey, extra magenta", () => {
    expect(deviationColor(0)).toBe(GREEN);
    expect(deviationColor(0.01)).toBe(GREEN);
    expect(deviationColor(0.0101)).toBe(YELLOW);
    expect(deviationColor(0.0499)).toBe(YELLOW);
    expect(deviationColor(0.05)).toBe(ORANGE);
    expect(deviationColor(0.1499)).toBe(ORANGE);
    expect(deviationColor(0.15)).toBe(RED);
    expect(deviationColor(3)).toBe(RED);
    const r = parseBimReport(fixture);
    expect(r.components.map(componentColor)).toEqual([GREEN, YELLOW, ORANGE, RED, GREEN, MISSING_COLOR, EXTRA_COLOR]);
    expect(new Set([GREEN, YELLOW, ORANGE, RED, MISSING_COLOR, EXTRA_COLOR]).size).toBe(6);
  });

  it("says deviations in millimetres", () => {
    expect(deviationText(0.004)).toBe("4.0 mm");
    expect(deviationText(0.182)).toBe("182 mm");
    expect(deviationText(null)).toBe("—");
    expect(deviationMm(0.0625)).toBe("62.5");
    expect(deviationMm(0.283)).toBe("283");
  });
});

describe("sortComponents", () => {
  const r = parseBimReport(fixture);
  it("sorts by deviation either way with the unmeasured ones last", () => {
    const down = sortComponents(r.components, "deviation", true).map((c) => c.deviation);
    expect(down).toEqual([0.182, 0.062, 0.031, 0.01, 0.004, null, null]);
    const up = sortComponents(r.components, "deviation", false).map((c) => c.deviation);
    expect(up).toEqual([0.004, 0.01, 0.031, 0.062, 0.182, null, null]);
    // Ties and nulls in a stable order (by guid), and the input is left as it was.
    const nulls = sortComponents(r.components, "deviation", true).slice(5).map((c) => c.guid);
    expect(nulls).toEqual(["0Ld7pE$rT1a9bQ2sWk3uHx", "asbuilt-extra-0001"]);
    expect(r.components[0].deviation).toBe(0.004);
  });

  it("sorts by status (corrected first) and by type", () => {
    expect(sortComponents(r.components, "status", false).map((c) => c.status)).toEqual(["corrected", "corrected", "corrected", "confirmed", "confirmed", "missing", "extra"]);
    expect(sortComponents(r.components, "type", false).map((c) => c.type)[0]).toBe("duct_segment");
  });
});

describe("frames", () => {
  it("takes design-frame points back into the scan frame, keeping mm at x = 500000", () => {
    const r = parseBimReport(fixture);
    const back = invertRigid(r.scanToDesign);
    const scan: [number, number, number] = [500123.4567, 4000456.789, 101.234];
    const design = applyTransform(r.scanToDesign, scan);
    expect(design[0]).toBeCloseTo(4500020 - 4000456.789, 6);
    const again = applyTransform(back, design);
    for (let a = 0; a < 3; a++) expect(Math.abs(again[a] - scan[a])).toBeLessThan(1e-6);
  });
});
