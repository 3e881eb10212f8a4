// Opens any IFC (IFC2X3 or IFC4) with web-ifc and prints, as one JSON
// object on stdout, what an independent reader sees of it: the schema, the
// count of every entity type, every GlobalId, the property sets of each
// object (by its GlobalId: set name -> property name -> value), and for
// every pipe/duct segment whose body is one IfcExtrudedAreaSolid the axis in
// world coordinates (file units; placements composed here, profile radius or
// width/height). AsBuilt's updater tests compare two such inventories.
// Usage: node ifc_inventory.js FILE.ifc   (exit 1 with a message on failure)
'use strict';
const fs = require('fs');
const WebIFC = require('web-ifc');

const typeNames = new Map();
for (const [name, code] of Object.entries(WebIFC)) {
  if (/^IFC[A-Z0-9]+$/.test(name) && typeof code === 'number') typeNames.set(code, name);
}

// web-ifc hands IFC2X3 lists out as plain numbers, IFC4 ones as {value}.
function num(c) { return typeof c === 'number' ? c : c.value; }
function vec(p) { return p.Coordinates.map(num); }
function dirOf(d) { const v = d.DirectionRatios.map(num); const n = Math.hypot(...v); return v.map((x) => x / n); }
function dot(a, b) { return a.reduce((s, x, i) => s + x * b[i], 0); }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function unit(a) { const n = Math.hypot(...a); return a.map((x) => x / n); }

// IfcAxis2Placement3D (resolved) -> frame with IFC's default axes.
function frameOf(p) {
  const o = vec(p.Location);
  while (o.length < 3) o.push(0);
  const z = p.Axis ? dirOf(p.Axis) : [0, 0, 1];
  let x = p.RefDirection ? dirOf(p.RefDirection) : [1, 0, 0];
  while (x.length < 3) x.push(0);
  x = unit(x.map((c, i) => c - dot(x, z) * z[i]));
  return { o, x, y: cross(z, x), z };
}
function apply(f, v) { return [0, 1, 2].map((i) => f.o[i] + f.x[i] * v[0] + f.y[i] * v[1] + f.z[i] * v[2]); }
function applyDir(f, v) { return [0, 1, 2].map((i) => f.x[i] * v[0] + f.y[i] * v[1] + f.z[i] * v[2]); }
function compose(parent, local) {
  return { o: apply(parent, local.o), x: applyDir(parent, local.x), y: applyDir(parent, local.y), z: applyDir(parent, local.z) };
}
function worldFrame(api, model, placementId) {
  const lp = api.GetLine(model, placementId, false);
  const local = frameOf(api.GetLine(model, lp.RelativePlacement.value, true));
  return lp.PlacementRelTo ? compose(worldFrame(api, model, lp.PlacementRelTo.value), local) : local;
}

function value(v) {
  if (v === null || v === undefined) return null;
  if (Array.isArray(v)) return v.map(value);
  return v.value !== undefined ? v.value : v;
}

function segmentAxis(api, model, id) {
  const el = api.GetLine(model, id, false);
  if (!el.ObjectPlacement || !el.Representation) return null;
  const shape = api.GetLine(model, el.Representation.value, true);
  const rep = shape.Representations.find((r) => r.RepresentationIdentifier && r.RepresentationIdentifier.value === 'Body');
  if (!rep || rep.Items.length !== 1 || rep.Items[0].type !== WebIFC.IFCEXTRUDEDAREASOLID) return null;
  const solid = rep.Items[0];
  const frame = worldFrame(api, model, el.ObjectPlacement.value);
  const sf = solid.Position ? compose(frame, frameOf(solid.Position)) : frame;
  const profile = solid.SweptArea;
  const centre = profile.Position ? vec(profile.Position.Location) : [0, 0];
  const start = apply(sf, [centre[0], centre[1], 0]);
  const d = applyDir(sf, dirOf(solid.ExtrudedDirection));
  const end = start.map((s, i) => s + d[i] * solid.Depth.value);
  const out = { start, end, profile: typeNames.get(profile.type) || String(profile.type) };
  if (profile.Radius) out.radius = profile.Radius.value;
  if (profile.XDim) { out.xDim = profile.XDim.value; out.yDim = profile.YDim.value; }
  return out;
}

async function main() {
  const path = process.argv[2];
  if (!path) throw new Error('usage: node ifc_inventory.js FILE.ifc');
  const api = new WebIFC.IfcAPI();
  await api.Init();
  if (api.SetLogLevel) api.SetLogLevel(WebIFC.LogLevel.LOG_LEVEL_OFF);
  const model = api.OpenModel(new Uint8Array(fs.readFileSync(path)));
  if (model < 0) throw new Error(`web-ifc could not open ${path}`);
  const out = { webIfcVersion: api.GetVersion(), schema: api.GetModelSchema(model), counts: {}, globalIds: [], psets: {}, segments: {} };
  const all = api.GetAllLines(model);
  const guidOf = new Map();
  for (let i = 0; i < all.size(); i++) {
    const id = all.get(i);
    const name = typeNames.get(api.GetLineType(model, id)) || `TYPE${api.GetLineType(model, id)}`;
    out.counts[name] = (out.counts[name] || 0) + 1;
  }
  for (let i = 0; i < all.size(); i++) {
    const id = all.get(i);
    let line = null;
    try { line = api.GetLine(model, id, false); } catch (e) { continue; }
    if (line && line.GlobalId && line.GlobalId.value) { out.globalIds.push(line.GlobalId.value); guidOf.set(id, line.GlobalId.value); }
  }
  const rels = api.GetLineIDsWithType(model, WebIFC.IFCRELDEFINESBYPROPERTIES);
  for (let i = 0; i < rels.size(); i++) {
    const rel = api.GetLine(model, rels.get(i), false);
    const pset = api.GetLine(model, rel.RelatingPropertyDefinition.value, false);
    if (!pset.HasProperties) continue;
    const values = {};
    for (const ref of pset.HasProperties) {
      const prop = api.GetLine(model, ref.value, false);
      values[prop.Name.value] = prop.NominalValue !== undefined ? value(prop.NominalValue)
        : prop.ListValues !== undefined ? value(prop.ListValues) : prop.EnumerationValues !== undefined ? value(prop.EnumerationValues) : null;
    }
    for (const obj of rel.RelatedObjects) {
      const g = guidOf.get(obj.value);
      if (!g) continue;
      out.psets[g] = out.psets[g] || {};
      out.psets[g][pset.Name ? pset.Name.value : ''] = values;
    }
  }
  for (const type of [WebIFC.IFCPIPESEGMENT, WebIFC.IFCDUCTSEGMENT, WebIFC.IFCFLOWSEGMENT]) {
    const ids = api.GetLineIDsWithType(model, type);
    for (let i = 0; i < ids.size(); i++) {
      const axis = segmentAxis(api, model, ids.get(i));
      if (axis) out.segments[guidOf.get(ids.get(i))] = axis;
    }
  }
  api.CloseModel(model);
  process.stdout.write(JSON.stringify(out) + '\n');
}

main().catch((e) => { process.stderr.write(`ifc_inventory.js: ${e.stack || e}\n`); process.exit(1); });
