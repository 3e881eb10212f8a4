import { describe, expect, it } from "vitest";
import { ViewIndex, ViewTile, type ViewTileInfo } from "../gen/asbuilt/v1/views";
import { AsbuiltClient } from "../api/client";
import { fakeGateway } from "../api/grpc_web_fake";
import { GetViewTilesRequest } from "../gen/asbuilt/v1/views";
import { decodeTilePart, LodLoader, selectTiles, tileBounds, type CameraView, type TilePart } from "./lod_loader";

// A 16 m cube at a georeferenced origin: root tile, 2 children (x halves), a grandchild.
function cell(level: number, x: number, parent: number, points: number): ViewTileInfo {
  return { level, x, y: 0, z: 0, parent, pointCount: points };
}
const index = ViewIndex.create({
  datasetId: "ds_1", origin: { x: 500000, y: 4000000, z: 100 }, pointCount: 1000 + 4000 + 4000 + 9000,
  rootCellSize: 16 / 128, levelCount: 3, channels: ["intensity", "label"],
  bounds: { min: { x: 500000, y: 4000000, z: 100 }, max: { x: 500016, y: 4000016, z: 116 } },
  cubeMin: { x: 500000, y: 4000000, z: 100 }, cubeSize: 16,
  tiles: [cell(0, 0, -1, 1000), cell(1, 0, 0, 4000), cell(1, 1, 0, 4000), cell(2, 0, 1, 9000)],
});

const everywhere = (position: [number, number, number]): CameraView => ({ position, pixelsPerRadian: 800, visible: () => true });
const options = { budget: 1e9, loadedPoints: 0, maxTiles: 10, maxPoints: 1e9 };

describe("selectTiles", () => {
  it("starts with the root alone", () => {
    expect(selectTiles(index, new Set(), new Set(), everywhere([8, -20, 8]), options).tiles).toEqual([0]);
  });

  it("then the children, nearest to the camera first; next, where the loaded spacing is coarsest on screen", () => {
    // Camera near the x = 0..8 half: tile 1 projects larger than tile 2.
    const choice = selectTiles(index, new Set([0]), new Set(), everywhere([2, -3, 8]), options);
    expect(choice.tiles).toEqual([1, 2]);
    expect(choice.points).toBe(8000);
    // Tile 2's region shows the root's spacing (0.125 m at 3 m), tile 3's region tile 1's (half that): 2 first.
    expect(selectTiles(index, new Set([0, 1]), new Set(), everywhere([2, -3, 8]), options).tiles).toEqual([2, 3]);
    // A grandchild is never chosen before its parent is loaded.
    expect(selectTiles(index, new Set([0, 2]), new Set(), everywhere([2, -3, 8]), options).tiles).toEqual([1]);
  });

  it("skips tiles outside the frustum, pending tiles and detail finer than a pixel", () => {
    const leftOnly: CameraView = { position: [2, -3, 8], pixelsPerRadian: 800, visible: (min) => min[0] < 8 };
    expect(selectTiles(index, new Set([0]), new Set(), leftOnly, options).tiles).toEqual([1]);
    expect(selectTiles(index, new Set([0]), new Set([1]), everywhere([2, -3, 8]), options).tiles).toEqual([2]);
    // From 10 km, a root cell of 12.5 cm is far below a pixel: nothing beyond the root.
    expect(selectTiles(index, new Set([0]), new Set(), everywhere([8, -10000, 8]), options).tiles).toEqual([]);
  });

  it("keeps within the point budget and the batch limits", () => {
    expect(selectTiles(index, new Set([0]), new Set(), everywhere([2, -3, 8]), { ...options, budget: 6000, loadedPoints: 1000 }).tiles).toEqual([1]);
    expect(selectTiles(index, new Set([0]), new Set(), everywhere([2, -3, 8]), { ...options, maxTiles: 1 }).tiles).toEqual([1]);
    expect(selectTiles(index, new Set([0]), new Set(), everywhere([2, -3, 8]), { ...options, maxPoints: 5000 }).tiles).toEqual([1]);
  });
});

function tilePart(tile: number, first: number, count: number): ViewTile {
  const positions = new Uint8Array(12 * count + 1).subarray(1); // deliberately unaligned
  const intensity = new Uint8Array(2 * count);
  const labels = new Uint8Array(4 * count);
  const v = new DataView(positions.buffer, positions.byteOffset);
  for (let i = 0; i < count; i++) {
    v.setFloat32(12 * i, tile + (first + i) / 1000, true);
    v.setFloat32(12 * i + 4, -1.5, true);
    v.setFloat32(12 * i + 8, 2.25, true);
    new DataView(intensity.buffer).setUint16(2 * i, 65535, true);
    new DataView(labels.buffer).setInt32(4 * i, 4, true);
  }
  return ViewTile.create({ tile, firstPoint: first, pointCount: count, positions, intensity, labels });
}

describe("tileBounds", () => {
  it("places a tile's octree cell in the local frame", () => {
    expect(tileBounds(index, index.tiles[2], [500000, 4000000, 100])).toEqual({ min: [8, 0, 0], max: [16, 8, 8] });
    expect(tileBounds(index, index.tiles[3], [500000, 4000000, 0])).toEqual({ min: [0, 0, 100], max: [4, 4, 104] });
  });
});

describe("decodeTilePart", () => {
  it("reads little-endian channels from unaligned bytes", () => {
    const p = decodeTilePart(tilePart(2, 10, 3), ["intensity", "label"]);
    expect(Array.from(p.positions.slice(0, 3))).toEqual([Math.fround(2.01), -1.5, 2.25]);
    expect(Array.from(p.intensity!)).toEqual([65535, 65535, 65535]);
    expect(Array.from(p.labels!)).toEqual([4, 4, 4]);
    expect(p.rgb).toBeUndefined();
  });

  it("refuses a part whose channel size does not match its point count", () => {
    const bad = tilePart(0, 0, 3);
    bad.pointCount = 4;
    expect(() => decodeTilePart(bad, [])).toThrow("tile 0 points 0+4 positions: 36 bytes for 4 points, expected 48");
  });
});

describe("LodLoader", () => {
  function server(options: { short?: boolean } = {}) {
    return fakeGateway((call) => {
      if (call.url.endsWith("/GetViewIndex")) return { messages: [ViewIndex.toBinary(index)] };
      const req = GetViewTilesRequest.fromBinary(call.request);
      const parts: ViewTile[] = [];
      for (const t of req.tiles) {
        const n = index.tiles[t].pointCount;
        // Big tiles come in two parts, as the server cuts them.
        const half = Math.floor(n / 2);
        parts.push(tilePart(t, 0, half));
        if (!options.short) parts.push(tilePart(t, half, n - half));
      }
      return { messages: parts.map((p) => ViewTile.toBinary(p)) };
    });
  }

  it("loads the root, then refines to every tile the camera needs, joining parts", async () => {
    const gw = server();
    const parts: TilePart[] = [];
    const loader = new LodLoader(new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }), "ds_1", { addTilePart: (p) => parts.push(p) }, { budget: 1e9, batchTiles: 8, batchPoints: 1e9 });
    await loader.open();
    expect(loader.origin).toEqual([500000, 4000000, 100]);
    await loader.update(everywhere([2, -3, 8]));
    expect([...loader.loaded].sort()).toEqual([0, 1, 2, 3]);
    expect(loader.loadedPoints).toBe(18000);
    const requested = gw.calls.filter((c) => c.url.endsWith("/GetViewTiles")).map((c) => GetViewTilesRequest.fromBinary(c.request).tiles);
    expect(requested[0]).toEqual([0]); // first points: the root alone
    expect(requested.flat().sort()).toEqual([0, 1, 2, 3]);
    expect(parts[0].tile).toBe(0);
  });

  it("stops refining once the budget is capped (a renderer that cannot keep up)", async () => {
    const gw = server();
    const loader = new LodLoader(new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }), "ds_1", { addTilePart: () => {} });
    await loader.open();
    loader.capBudget(1000);
    loader.capBudget(1e9); // never raised again
    await loader.update(everywhere([2, -3, 8]));
    expect([...loader.loaded]).toEqual([0]);
    expect(loader.budgetPoints).toBe(1000);
  });

  it("reports a tile the server sent short", async () => {
    const gw = server({ short: true });
    const loader = new LodLoader(new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }), "ds_1", { addTilePart: () => {} });
    const errors: unknown[] = [];
    loader.onError = (e) => errors.push(e);
    await loader.open();
    await loader.update(everywhere([2, -3, 8]));
    expect(String(errors[0])).toContain("tile 0: the server sent 500 of 1000 points");
  });
});
