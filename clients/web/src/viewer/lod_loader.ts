// Loads a dataset's level-of-detail view (asbuilt.v1.ViewService) tile by
// tile: the root tile first (a subsample of the whole cloud: first points on
// screen at once), then the children of loaded tiles that the camera sees
// with the coarsest on-screen spacing, until the point budget is spent.
import type { ViewIndex, ViewTile, ViewTileInfo } from "../gen/asbuilt/v1/views";
import type { AsbuiltClient, Vec3 } from "../api/client";

export interface TilePart {
  tile: number;
  first: number;
  count: number;
  positions: Float32Array; // x, y, z offsets from the view's origin
  rgb?: Uint8Array;
  intensity?: Uint16Array; // 0..65535 = 0..1
  labels?: Int32Array;
  objectIds?: Int32Array;
}

// Copies `bytes` (any alignment) into a typed array of little-endian values.
function littleEndian<T extends Float32Array | Uint16Array | Int32Array>(
  bytes: Uint8Array,
  width: number,
  count: number,
  make: (n: number) => T,
  read: (v: DataView, at: number) => number,
  what: string,
): T {
  if (bytes.length !== width * count) {
    throw new Error(`${what}: ${bytes.length} bytes for ${count} points, expected ${width * count}`);
  }
  const out = make(count * (width === 12 ? 3 : 1));
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const step = width === 12 ? 4 : width;
  for (let i = 0; i < out.length; i++) out[i] = read(view, i * step);
  return out;
}

export function decodeTilePart(part: ViewTile, channels: readonly string[]): TilePart {
  const n = part.pointCount;
  const what = `tile ${part.tile} points ${part.firstPoint}+${n}`;
  const decoded: TilePart = {
    tile: part.tile,
    first: part.firstPoint,
    count: n,
    positions: littleEndian(part.positions, 12, n, (k) => new Float32Array(k), (v, at) => v.getFloat32(at, true), `${what} positions`),
  };
  if (channels.includes("rgb")) {
    if (part.rgb.length !== 3 * n) throw new Error(`${what} rgb: ${part.rgb.length} bytes, expected ${3 * n}`);
    decoded.rgb = part.rgb.slice();
  }
  if (channels.includes("intensity")) {
    decoded.intensity = littleEndian(part.intensity, 2, n, (k) => new Uint16Array(k), (v, at) => v.getUint16(at, true), `${what} intensity`);
  }
  if (channels.includes("label")) {
    decoded.labels = littleEndian(part.labels, 4, n, (k) => new Int32Array(k), (v, at) => v.getInt32(at, true), `${what} labels`);
  }
  if (channels.includes("object_id")) {
    decoded.objectIds = littleEndian(part.objectIds, 4, n, (k) => new Int32Array(k), (v, at) => v.getInt32(at, true), `${what} object ids`);
  }
  return decoded;
}

// What the loader needs to know of the camera, in the view's local frame.
export interface CameraView {
  position: Vec3;
  // Screen pixels per radian of view angle (viewport height / vertical fov).
  pixelsPerRadian: number;
  // Whether any of the box is inside the view frustum.
  visible(min: Vec3, max: Vec3): boolean;
}

export interface TileChoice {
  tiles: number[];
  points: number;
}

// A tile's octree cell in the view's local frame (offsets from the origin).
export function tileBounds(index: ViewIndex, t: ViewTileInfo, origin: Vec3): { min: Vec3; max: Vec3 } {
  const c = index.cubeMin!;
  const size = index.cubeSize / 2 ** t.level;
  const min: Vec3 = [c.x - origin[0] + size * t.x, c.y - origin[1] + size * t.y, c.z - origin[2] + size * t.z];
  return { min, max: [min[0] + size, min[1] + size, min[2] + size] };
}

// On-screen size (px) of a tile's point spacing seen from the camera.
export function projectedSpacing(index: ViewIndex, tile: ViewTileInfo, camera: CameraView, origin: Vec3): number {
  const { min, max } = tileBounds(index, tile, origin);
  let d2 = 0;
  for (let a = 0; a < 3; a++) {
    const c = camera.position[a];
    const gap = c < min[a] ? min[a] - c : c > max[a] ? c - max[a] : 0;
    d2 += gap * gap;
  }
  const spacing = index.rootCellSize / 2 ** tile.level;
  return (spacing / Math.max(Math.sqrt(d2), spacing)) * camera.pixelsPerRadian;
}

// The next tiles to load: those whose parent is loaded (the root first),
// visible, with points spaced at least `minPixels` apart on screen, coarsest
// on screen first, within the budget. Tiles in `pending` are being loaded.
export function selectTiles(
  index: ViewIndex,
  loaded: ReadonlySet<number>,
  pending: ReadonlySet<number>,
  camera: CameraView,
  options: { budget: number; loadedPoints: number; maxTiles: number; maxPoints: number; minPixels?: number },
): TileChoice {
  const origin: Vec3 = [index.origin!.x, index.origin!.y, index.origin!.z];
  const minPixels = options.minPixels ?? 0.75;
  const candidates: { tile: number; score: number }[] = [];
  index.tiles.forEach((t, i) => {
    if (loaded.has(i) || pending.has(i)) return;
    if (i !== 0 && !loaded.has(t.parent)) return;
    if (i === 0) {
      candidates.push({ tile: 0, score: Infinity });
      return;
    }
    const { min, max } = tileBounds(index, t, origin);
    if (!camera.visible(min, max)) return;
    const score = projectedSpacing(index, index.tiles[t.parent], camera, origin);
    if (score >= minPixels) candidates.push({ tile: i, score });
  });
  candidates.sort((a, b) => b.score - a.score || a.tile - b.tile);
  const tiles: number[] = [];
  let points = 0;
  for (const c of candidates) {
    const n = index.tiles[c.tile].pointCount;
    if (tiles.length >= options.maxTiles) break;
    if (tiles.length > 0 && points + n > options.maxPoints) break;
    if (options.loadedPoints + points + n > options.budget && c.tile !== 0) continue;
    tiles.push(c.tile);
    points += n;
  }
  return { tiles, points };
}

export interface LodSink {
  addTilePart(part: TilePart): void;
}

export interface LodLoaderOptions {
  budget: number;     // points kept at most
  batchTiles: number; // per GetViewTiles call
  batchPoints: number;
}

export const DEFAULT_LOD_OPTIONS: LodLoaderOptions = { budget: 3_000_000, batchTiles: 24, batchPoints: 600_000 };

export class LodLoader {
  index: ViewIndex | null = null;
  readonly loaded = new Set<number>();
  private readonly pending = new Set<number>();
  private loadedPoints_ = 0;
  private busy = false;
  private again = false;
  private disposed = false;
  private readonly abort = new AbortController();
  private camera: CameraView | null = null;
  private prefetchedRoot: Promise<ViewTile[]> | null = null;
  onError: (e: unknown) => void = () => {};
  onIdle: () => void = () => {};

  constructor(
    private readonly client: AsbuiltClient,
    readonly datasetId: string,
    private readonly sink: LodSink,
    private readonly options: LodLoaderOptions = DEFAULT_LOD_OPTIONS,
  ) {
    this.budget = options.budget;
  }
  private budget: number;

  // Lowers the point budget (never raises it): the renderer cannot keep up.
  capBudget(points: number): void {
    this.budget = Math.min(this.budget, points);
  }
  get budgetPoints(): number {
    return this.budget;
  }

  get loadedPoints(): number {
    return this.loadedPoints_;
  }
  get origin(): Vec3 {
    const o = this.index!.origin!;
    return [o.x, o.y, o.z];
  }

  // The index, with the root tile requested beside it: every view has a
  // tile 0, so the first points need not wait for the index to arrive.
  async open(): Promise<ViewIndex> {
    const root = this.collect([0]);
    root.catch(() => undefined); // reported when fetch() consumes it
    this.prefetchedRoot = root;
    this.index = await this.client.viewIndex(this.datasetId);
    return this.index;
  }

  private async collect(tiles: number[]): Promise<ViewTile[]> {
    const parts: ViewTile[] = [];
    for await (const part of this.client.viewTiles(this.datasetId, tiles, this.abort.signal)) parts.push(part);
    return parts;
  }

  private async *parts(tiles: number[]): AsyncGenerator<ViewTile> {
    const root = this.prefetchedRoot;
    if (root && tiles.length === 1 && tiles[0] === 0) {
      this.prefetchedRoot = null;
      yield* await root;
      return;
    }
    yield* this.client.viewTiles(this.datasetId, tiles, this.abort.signal);
  }

  // Loads what the camera now calls for; calls made while a batch is in
  // flight are folded into one more round after it.
  async update(camera: CameraView): Promise<void> {
    this.camera = camera;
    if (this.busy) {
      this.again = true;
      return;
    }
    this.busy = true;
    try {
      do {
        this.again = false;
        while (!this.disposed && this.index) {
          const choice = selectTiles(this.index, this.loaded, this.pending, this.camera!, {
            budget: this.budget,
            loadedPoints: this.loadedPoints_,
            maxTiles: this.options.batchTiles,
            maxPoints: this.options.batchPoints,
          });
          if (choice.tiles.length === 0) break;
          await this.fetch(choice.tiles);
        }
      } while (this.again && !this.disposed);
    } catch (e) {
      if (!this.disposed) this.onError(e);
    } finally {
      this.busy = false;
    }
    if (!this.disposed) this.onIdle();
  }

  private async fetch(tiles: number[]): Promise<void> {
    for (const t of tiles) this.pending.add(t);
    const received = new Map<number, number>();
    try {
      for await (const part of this.parts(tiles)) {
        if (this.disposed) return;
        const decoded = decodeTilePart(part, this.index!.channels);
        this.sink.addTilePart(decoded);
        this.loadedPoints_ += decoded.count;
        const got = (received.get(part.tile) ?? 0) + decoded.count;
        received.set(part.tile, got);
        if (got === this.index!.tiles[part.tile].pointCount) this.loaded.add(part.tile);
      }
    } finally {
      for (const t of tiles) this.pending.delete(t);
    }
    for (const t of tiles) {
      if (!this.loaded.has(t)) throw new Error(`tile ${t}: the server sent ${received.get(t) ?? 0} of ${this.index!.tiles[t].pointCount} points`);
    }
  }

  dispose(): void {
    this.disposed = true;
    this.abort.abort();
  }
}
