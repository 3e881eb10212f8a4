// A bim_update report.json (core/bim_update/bim_update_report.cpp's schema)
// made from the generated rack's ground truth, so the end-to-end test can
// draw BIM deviations over a real cloud without a bim_update job: each pipe
// a segment whose design sits `deviation` beside the scanned axis, elbows
// and tees as fittings, one pipe missing, one extra, and one beam as a
// rectangular duct.
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const round = { shape: "round" };
const DEVIATIONS = [0.004, 0.025, 0.08, 0.2, 0.008, 0.045, 0.12, 0.3];

function segment(start, end, section) {
  const length = Math.hypot(end[0] - start[0], end[1] - start[1], end[2] - start[2]);
  return { start, end, length, section };
}

export function rackBimReport(truth) {
  const components = [];
  const pipes = truth.objects.filter((o) => o.type === "pipe" && o.cylinder);
  pipes.forEach((p, i) => {
    const { axis_point: a, direction: d, radius, length } = p.cylinder;
    const b = add(a, mul(d, length));
    const section = { ...round, radius, diameter: 2 * radius };
    const guid = `rack-pipe-${String(i).padStart(2, "0")}`;
    if (i === 1) {
      components.push({ guid, name: p.name, type: "pipe_segment", status: "missing", design: segment(a, b, section), as_built: null, deviation: null, match_confidence: 0, corrections: 0, inferred: false, size_differs: false });
      return;
    }
    if (i === 2) {
      components.push({ guid, name: p.name, type: "pipe_segment", status: "extra", design: null, as_built: segment(a, b, section), deviation: 0, match_confidence: 0, corrections: 0, inferred: false, size_differs: false });
      return;
    }
    const dev = DEVIATIONS[i % DEVIATIONS.length];
    const shift = [0, 0, dev];  // the design a little higher than the installed pipe
    components.push({
      guid, name: p.name, type: "pipe_segment", status: dev <= 0.01 ? "confirmed" : "corrected",
      design: segment(add(a, shift), add(b, shift), section), as_built: segment(a, b, section),
      deviation: dev, match_confidence: 0.9, corrections: dev <= 0.01 ? 0 : 1, inferred: false, size_differs: false,
    });
  });
  for (const f of truth.objects.filter((o) => o.type === "elbow" || o.type === "tee")) {
    const centre = mul(add(f.bounds.min, f.bounds.max), 0.5);
    const radius = Math.min(...[0, 1, 2].map((k) => f.bounds.max[k] - f.bounds.min[k])) / 2;
    const section = { ...round, radius, diameter: 2 * radius };
    components.push({ guid: `rack-${f.type}-${f.id}`, name: f.name, type: "pipe_fitting", fitting: f.type, status: "confirmed", design: { centre, section }, as_built: { centre, section }, deviation: 0.006, match_confidence: 0.8, corrections: 0, inferred: false, size_differs: false });
  }
  const beam = truth.objects.find((o) => o.type === "beam");
  const { min, max } = beam.bounds;
  const ext = [0, 1, 2].map((k) => max[k] - min[k]);
  const along = ext.indexOf(Math.max(...ext));
  const mid = mul(add(min, max), 0.5);
  const start = [...mid], end = [...mid];
  start[along] = min[along];
  end[along] = max[along];
  const across = ext.filter((_, k) => k !== along && k !== 2)[0] ?? ext[0];
  const duct = { shape: "rectangular", width: across, height: ext[2] };
  components.push({ guid: "rack-duct-beam", name: `${beam.name} (as duct)`, type: "duct_segment", status: "corrected", design: segment(add(start, [0, 0.06, 0]), add(end, [0, 0.06, 0]), duct), as_built: segment(start, end, duct), deviation: 0.06, match_confidence: 0.7, corrections: 1, inferred: true, size_differs: false });
  const count = (s) => components.filter((c) => c.status === s).length;
  return {
    units: "m",
    design: { file: "rack-design.ifc", schema: "IFC4", components: components.length },
    registration: { mode: "none", scan_to_design: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]] },
    summary: { confirmed: count("confirmed"), corrected: count("corrected"), missing: count("missing"), extra: count("extra"), mean_deviation: 0.07, max_deviation: 0.3 },
    components,
    classes: {},
  };
}
