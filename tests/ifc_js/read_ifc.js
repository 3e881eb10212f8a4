// Opens an IFC file with web-ifc and prints, as one JSON object on stdout,
// what an independent reader sees: schema, entity counts, units, the map
// conversion, and for every IfcPipeSegment its name, GlobalId, placement
// (composed here from the IfcLocalPlacement chain), extrusion depth, profile
// radius, property sets, and the mesh web-ifc's own geometry engine makes of
// it (vertices in world coordinates, via web-ifc's placement matrix).
// Usage: node read_ifc.js FILE.ifc   (exit 1 with a message on failure)
'use strict';
const fs = require('fs');
const WebIFC = require('web-ifc');

function vec(line) { return line ? line.Coordinates.map((c) => c.value) : null; }
function sub(a, b) { return a.map((x, i) => x - b[i]); }
function dot(a, b) { return a.reduce((s, x, i) => s + x * b[i], 0); }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function norm(a) { return Math.sqrt(dot(a, a)); }
function unit(a) { const n = norm(a); return a.map((x) => x / n); }

// IfcAxis2Placement3D -> {o, x, y, z} with IFC's defaults for missing axes.
function axes(api, model, id) {
  const p = api.GetLine(model, id, true);
  const o = vec(p.Location);
  const z = p.Axis ? unit(p.Axis.DirectionRatios.map((c) => c.value)) : [0, 0, 1];
  let xr = p.RefDirection ? p.RefDirection.DirectionRatios.map((c) => c.value) : [1, 0, 0];
  xr = unit(sub(xr, z.map((c) => c * dot(xr, z))));
  return { o, x: xr, y: cross(z, xr), z };
}
function apply(frame, v) {
  return [0, 1, 2].map((i) => frame.o[i] + frame.x[i] * v[0] + frame.y[i] * v[1] + frame.z[i] * v[2]);
}
function applyDir(frame, v) {
  return [0, 1, 2].map((i) => frame.x[i] * v[0] + frame.y[i] * v[1] + frame.z[i] * v[2]);
}
// World frame of an IfcLocalPlacement: compose the chain up to the root.
function worldFrame(api, model, placementId) {
  const lp = api.GetLine(model, placementId, false);
  const local = axes(api, model, lp.RelativePlacement.value);
  if (!lp.PlacementRelTo) return local;
  const parent = worldFrame(api, model, lp.PlacementRelTo.value);
  return { o: apply(parent, local.o), x: applyDir(parent, local.x), y: applyDir(parent, local.y), z: applyDir(parent, local.z) };
}

function count(api, model, type) { return api.GetLineIDsWithType(model, type).size(); }
function ids(api, model, type) {
  const v = api.GetLineIDsWithType(model, type);
  const out = [];
  for (let i = 0; i < v.size(); i++) out.push(v.get(i));
  return out;
}

function propertySets(api, model) {
  const byObject = new Map();
  for (const id of ids(api, model, WebIFC.IFCRELDEFINESBYPROPERTIES)) {
    const rel = api.GetLine(model, id, true);
    const pset = rel.RelatingPropertyDefinition;
    const values = {};
    for (const prop of pset.HasProperties) values[prop.Name.value] = prop.NominalValue ? prop.NominalValue.value : null;
    for (const obj of rel.RelatedObjects) {
      const key = obj.expressID;
      if (!byObject.has(key)) byObject.set(key, {});
      byObject.get(key)[pset.Name.value] = values;
    }
  }
  return byObject;
}

function meshReport(api, model, id, axis, start, radius) {
  const mesh = api.GetFlatMesh(model, id);
  let vertices = 0, minR = Infinity, maxR = -Infinity, minT = Infinity, maxT = -Infinity;
  for (let g = 0; g < mesh.geometries.size(); g++) {
    const placed = mesh.geometries.get(g);
    const m = placed.flatTransformation;  // column-major 4x4, doubles
    const geom = api.GetGeometry(model, placed.geometryExpressID);
    const data = api.GetVertexArray(geom.GetVertexData(), geom.GetVertexDataSize());
    for (let i = 0; i < data.length; i += 6) {  // x y z nx ny nz
      const x = data[i], y = data[i + 1], z = data[i + 2];
      // web-ifc hands out meshes Y-up (three.js): IFC's Z-up is (X, -Z, Y).
      const yUp = [m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13], m[2] * x + m[6] * y + m[10] * z + m[14]];
      const w = [yUp[0], -yUp[2], yUp[1]];
      const rel = sub(w, start);
      const t = dot(rel, axis);
      const r = norm(sub(rel, axis.map((c) => c * t)));
      minR = Math.min(minR, r); maxR = Math.max(maxR, r); minT = Math.min(minT, t); maxT = Math.max(maxT, t);
      vertices++;
    }
    if (typeof geom.delete === 'function') geom.delete();
  }
  if (typeof mesh.delete === 'function') mesh.delete();
  return { vertices, minRadial: minR, maxRadial: maxR, minAxial: minT, maxAxial: maxT, radius };
}

async function main() {
  const path = process.argv[2];
  if (!path) throw new Error('usage: node read_ifc.js FILE.ifc');
  const api = new WebIFC.IfcAPI();
  await api.Init();
  api.SetLogLevel(WebIFC.LogLevel.LOG_LEVEL_OFF);
  const model = api.OpenModel(new Uint8Array(fs.readFileSync(path)));
  if (model < 0) throw new Error(`web-ifc could not open ${path}`);
  const out = { webIfcVersion: api.GetVersion(), schema: api.GetModelSchema(model), counts: {}, units: [], mapConversion: null, pipes: [], globalIds: [] };
  for (const [name, type] of Object.entries({ IfcProject: WebIFC.IFCPROJECT, IfcSite: WebIFC.IFCSITE, IfcBuilding: WebIFC.IFCBUILDING,
    IfcBuildingStorey: WebIFC.IFCBUILDINGSTOREY, IfcPipeSegment: WebIFC.IFCPIPESEGMENT, IfcRelContainedInSpatialStructure: WebIFC.IFCRELCONTAINEDINSPATIALSTRUCTURE,
    IfcRelAggregates: WebIFC.IFCRELAGGREGATES, IfcRelDefinesByProperties: WebIFC.IFCRELDEFINESBYPROPERTIES, IfcMapConversion: WebIFC.IFCMAPCONVERSION })) {
    out.counts[name] = count(api, model, type);
  }
  const project = api.GetLine(model, ids(api, model, WebIFC.IFCPROJECT)[0], true);
  for (const u of project.UnitsInContext.Units) out.units.push({ type: u.UnitType.value, name: u.Name.value, prefix: u.Prefix ? u.Prefix.value : null });
  for (const id of ids(api, model, WebIFC.IFCMAPCONVERSION)) {
    const mc = api.GetLine(model, id, true);
    out.mapConversion = { eastings: mc.Eastings.value, northings: mc.Northings.value, height: mc.OrthogonalHeight.value,
      crs: mc.TargetCRS.Name.value, scale: mc.Scale ? mc.Scale.value : null };
  }
  const containedIn = new Map();
  for (const id of ids(api, model, WebIFC.IFCRELCONTAINEDINSPATIALSTRUCTURE)) {
    const rel = api.GetLine(model, id, false);
    for (const e of rel.RelatedElements) containedIn.set(e.value, api.GetLine(model, rel.RelatingStructure.value, false).Name.value);
  }
  const psets = propertySets(api, model);
  for (const type of [WebIFC.IFCPROJECT, WebIFC.IFCSITE, WebIFC.IFCBUILDING, WebIFC.IFCBUILDINGSTOREY, WebIFC.IFCPIPESEGMENT,
    WebIFC.IFCRELAGGREGATES, WebIFC.IFCRELCONTAINEDINSPATIALSTRUCTURE, WebIFC.IFCRELDEFINESBYPROPERTIES, WebIFC.IFCPROPERTYSET]) {
    for (const id of ids(api, model, type)) out.globalIds.push(api.GetLine(model, id, false).GlobalId.value);
  }
  for (const id of ids(api, model, WebIFC.IFCPIPESEGMENT)) {
    const pipe = api.GetLine(model, id, false);
    const frame = worldFrame(api, model, pipe.ObjectPlacement.value);
    const shape = api.GetLine(model, pipe.Representation.value, true);
    const rep = shape.Representations[0];
    const solid = rep.Items[0];
    const solidFrame = solid.Position ? axes(api, model, solid.Position.expressID) : { o: [0, 0, 0], x: [1, 0, 0], y: [0, 1, 0], z: [0, 0, 1] };
    const extrusion = applyDir(frame, applyDir(solidFrame, solid.ExtrudedDirection.DirectionRatios.map((c) => c.value)));
    const start = apply(frame, solidFrame.o);
    const axis = unit(extrusion);
    out.pipes.push({
      expressID: id, name: pipe.Name.value, globalId: pipe.GlobalId.value, predefinedType: pipe.PredefinedType ? pipe.PredefinedType.value : null,
      containedIn: containedIn.get(id) || null, representation: { identifier: rep.RepresentationIdentifier.value, type: rep.RepresentationType.value, item: solid.constructor.name },
      start, axis, depth: solid.Depth.value, radius: solid.SweptArea.Radius.value, profileType: solid.SweptArea.ProfileType.value,
      psets: psets.get(id) || {}, mesh: meshReport(api, model, id, axis, start, solid.SweptArea.Radius.value),
    });
  }
  api.CloseModel(model);
  process.stdout.write(JSON.stringify(out) + '\n');
}

main().catch((e) => { process.stderr.write(`read_ifc.js: ${e.stack || e}\n`); process.exit(1); });
