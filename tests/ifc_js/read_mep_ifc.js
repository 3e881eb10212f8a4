// Opens an MEP design IFC with web-ifc and prints, as one JSON object on
// stdout, what an independent reader sees: schema, entity counts, and per
// distribution element (pipe/duct segments and fittings) or building
// element (walls, columns, beams, slabs, proxies): GlobalId, name,
// PredefinedType, ObjectType, the storey it is contained in, its type
// object's name and entity, property sets (occurrence and type), its ports
// (GlobalId, flow direction, world position and Z axis composed from the
// IfcLocalPlacement chain) and the vertices of the mesh web-ifc's geometry
// engine makes of it (world coordinates; at most MAX_VERTICES, evenly
// strided). Port connections are listed by the GlobalIds of both elements.
// Usage: node read_mep_ifc.js FILE.ifc   (exit 1 with a message on failure)
'use strict';
const fs = require('fs');
const WebIFC = require('web-ifc');

const MAX_VERTICES = 600;

function vec(line) { return line ? line.Coordinates.map((c) => c.value) : null; }
function sub(a, b) { return a.map((x, i) => x - b[i]); }
function dot(a, b) { return a.reduce((s, x, i) => s + x * b[i], 0); }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function unit(a) { const n = Math.sqrt(dot(a, a)); return a.map((x) => x / n); }

function axes(api, model, id) {
  const p = api.GetLine(model, id, true);
  const o = vec(p.Location);
  const z = p.Axis ? unit(p.Axis.DirectionRatios.map((c) => c.value)) : [0, 0, 1];
  let xr = p.RefDirection ? p.RefDirection.DirectionRatios.map((c) => c.value) : [1, 0, 0];
  xr = unit(sub(xr, z.map((c) => c * dot(xr, z))));
  return { o, x: xr, y: cross(z, xr), z };
}
function apply(f, v) { return [0, 1, 2].map((i) => f.o[i] + f.x[i] * v[0] + f.y[i] * v[1] + f.z[i] * v[2]); }
function applyDir(f, v) { return [0, 1, 2].map((i) => f.x[i] * v[0] + f.y[i] * v[1] + f.z[i] * v[2]); }
function worldFrame(api, model, placementId) {
  const lp = api.GetLine(model, placementId, false);
  const local = axes(api, model, lp.RelativePlacement.value);
  if (!lp.PlacementRelTo) return local;
  const parent = worldFrame(api, model, lp.PlacementRelTo.value);
  return { o: apply(parent, local.o), x: applyDir(parent, local.x), y: applyDir(parent, local.y), z: applyDir(parent, local.z) };
}
function ids(api, model, type) {
  const v = api.GetLineIDsWithType(model, type);
  const out = [];
  for (let i = 0; i < v.size(); i++) out.push(v.get(i));
  return out;
}
function psetValues(pset) {
  const values = {};
  for (const prop of pset.HasProperties || []) values[prop.Name.value] = prop.NominalValue ? prop.NominalValue.value : null;
  return values;
}

function meshVertices(api, model, id) {
  const all = [];
  const mesh = api.GetFlatMesh(model, id);
  for (let g = 0; g < mesh.geometries.size(); g++) {
    const placed = mesh.geometries.get(g);
    const m = placed.flatTransformation;
    const geom = api.GetGeometry(model, placed.geometryExpressID);
    const data = api.GetVertexArray(geom.GetVertexData(), geom.GetVertexDataSize());
    for (let i = 0; i < data.length; i += 6) {
      const x = data[i], y = data[i + 1], z = data[i + 2];
      const yUp = [m[0] * x + m[4] * y + m[8] * z + m[12], m[1] * x + m[5] * y + m[9] * z + m[13], m[2] * x + m[6] * y + m[10] * z + m[14]];
      all.push([yUp[0], -yUp[2], yUp[1]]);  // web-ifc meshes are Y-up: IFC's Z-up is (X, -Z, Y)
    }
    if (typeof geom.delete === 'function') geom.delete();
  }
  if (typeof mesh.delete === 'function') mesh.delete();
  const stride = Math.max(1, Math.ceil(all.length / MAX_VERTICES));
  return { count: all.length, vertices: all.filter((_, i) => i % stride === 0) };
}

const ELEMENTS = {
  IfcPipeSegment: WebIFC.IFCPIPESEGMENT, IfcPipeFitting: WebIFC.IFCPIPEFITTING, IfcDuctSegment: WebIFC.IFCDUCTSEGMENT,
  IfcDuctFitting: WebIFC.IFCDUCTFITTING, IfcWall: WebIFC.IFCWALL, IfcColumn: WebIFC.IFCCOLUMN, IfcBeam: WebIFC.IFCBEAM,
  IfcSlab: WebIFC.IFCSLAB, IfcBuildingElementProxy: WebIFC.IFCBUILDINGELEMENTPROXY,
};
const OTHERS = {
  IfcDistributionPort: WebIFC.IFCDISTRIBUTIONPORT, IfcRelNests: WebIFC.IFCRELNESTS, IfcRelConnectsPorts: WebIFC.IFCRELCONNECTSPORTS,
  IfcRelDefinesByType: WebIFC.IFCRELDEFINESBYTYPE, IfcRelDefinesByProperties: WebIFC.IFCRELDEFINESBYPROPERTIES,
  IfcPipeSegmentType: WebIFC.IFCPIPESEGMENTTYPE, IfcPipeFittingType: WebIFC.IFCPIPEFITTINGTYPE,
  IfcDuctSegmentType: WebIFC.IFCDUCTSEGMENTTYPE, IfcDuctFittingType: WebIFC.IFCDUCTFITTINGTYPE,
  IfcRevolvedAreaSolid: WebIFC.IFCREVOLVEDAREASOLID, IfcExtrudedAreaSolid: WebIFC.IFCEXTRUDEDAREASOLID,
  IfcRelContainedInSpatialStructure: WebIFC.IFCRELCONTAINEDINSPATIALSTRUCTURE, IfcBuildingStorey: WebIFC.IFCBUILDINGSTOREY,
  IfcProject: WebIFC.IFCPROJECT, IfcMapConversion: WebIFC.IFCMAPCONVERSION,
};

async function main() {
  const path = process.argv[2];
  if (!path) throw new Error('usage: node read_mep_ifc.js FILE.ifc');
  const api = new WebIFC.IfcAPI();
  await api.Init();
  api.SetLogLevel(WebIFC.LogLevel.LOG_LEVEL_OFF);
  const model = api.OpenModel(new Uint8Array(fs.readFileSync(path)));
  if (model < 0) throw new Error(`web-ifc could not open ${path}`);
  const out = { schema: api.GetModelSchema(model), counts: {}, elements: [], connections: [] };
  for (const [name, type] of Object.entries({ ...ELEMENTS, ...OTHERS })) out.counts[name] = ids(api, model, type).length;

  const containedIn = new Map();
  for (const id of ids(api, model, WebIFC.IFCRELCONTAINEDINSPATIALSTRUCTURE)) {
    const rel = api.GetLine(model, id, false);
    const storey = api.GetLine(model, rel.RelatingStructure.value, false).Name.value;
    for (const e of rel.RelatedElements) containedIn.set(e.value, storey);
  }
  const typeOf = new Map();
  for (const id of ids(api, model, WebIFC.IFCRELDEFINESBYTYPE)) {
    const rel = api.GetLine(model, id, true);
    const type = rel.RelatingType;
    const psets = {};
    for (const p of type.HasPropertySets || []) psets[p.Name.value] = psetValues(p);
    for (const o of rel.RelatedObjects) {
      typeOf.set(o.expressID, { name: type.Name.value, entity: type.constructor.name, predefinedType: type.PredefinedType.value, psets });
    }
  }
  const psetsOf = new Map();
  for (const id of ids(api, model, WebIFC.IFCRELDEFINESBYPROPERTIES)) {
    const rel = api.GetLine(model, id, true);
    const pset = rel.RelatingPropertyDefinition;
    for (const o of rel.RelatedObjects) {
      if (!psetsOf.has(o.expressID)) psetsOf.set(o.expressID, {});
      psetsOf.get(o.expressID)[pset.Name.value] = psetValues(pset);
    }
  }
  const portOwner = new Map();
  const portsOf = new Map();
  for (const id of ids(api, model, WebIFC.IFCRELNESTS)) {
    const rel = api.GetLine(model, id, false);
    const owner = rel.RelatingObject.value;
    const ports = [];
    for (const p of rel.RelatedObjects) {
      const port = api.GetLine(model, p.value, false);
      const frame = worldFrame(api, model, port.ObjectPlacement.value);
      ports.push({ globalId: port.GlobalId.value, name: port.Name ? port.Name.value : null, flow: port.FlowDirection.value,
        predefinedType: port.PredefinedType ? port.PredefinedType.value : null, position: frame.o, direction: frame.z });
      portOwner.set(p.value, owner);
    }
    portsOf.set(owner, ports);
  }
  for (const [entity, type] of Object.entries(ELEMENTS)) {
    for (const id of ids(api, model, type)) {
      const e = api.GetLine(model, id, false);
      out.elements.push({
        expressID: id, entity, globalId: e.GlobalId.value, name: e.Name ? e.Name.value : null,
        predefinedType: e.PredefinedType ? e.PredefinedType.value : null, objectType: e.ObjectType ? e.ObjectType.value : null,
        containedIn: containedIn.get(id) || null, type: typeOf.get(id) || null, psets: psetsOf.get(id) || {},
        ports: portsOf.get(id) || [], mesh: meshVertices(api, model, id),
      });
    }
  }
  const guidOf = (id) => api.GetLine(model, id, false).GlobalId.value;
  for (const id of ids(api, model, WebIFC.IFCRELCONNECTSPORTS)) {
    const rel = api.GetLine(model, id, false);
    const a = rel.RelatingPort.value, b = rel.RelatedPort.value;
    out.connections.push({ relatingElement: guidOf(portOwner.get(a)), relatedElement: guidOf(portOwner.get(b)),
      relatingPort: guidOf(a), relatedPort: guidOf(b) });
  }
  api.CloseModel(model);
  process.stdout.write(JSON.stringify(out) + '\n');
}

main().catch((e) => { process.stderr.write(`read_mep_ifc.js: ${e.stack || e}\n`); process.exit(1); });
