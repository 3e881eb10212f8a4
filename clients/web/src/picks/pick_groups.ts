// Seed picks grouped into objects, as fit_pipes and measure take them: each
// pipe is one object of 1..100 picks (several picks on one pipe = one fit),
// measure takes one ground pick and one component pick. Coordinates are kept
// both in the viewer's local frame (for drawing) and global (origin + local,
// added in double: what the server gets, so georeferenced picks keep mm).
import type { Vec3 } from "../api/client";

export const MAX_PICKS_PER_OBJECT = 100; // the server's limit per seed group
export const MAX_OBJECTS = 1000;

export interface Pick {
  local: Vec3;
  global: Vec3;
}

export interface PickObject {
  id: string;
  picks: Pick[];
}

export type SeedTarget = "ground" | "component";

export class PickGroups {
  private objects_: PickObject[] = [];
  private active_: string | null = null;
  private seeds_: Partial<Record<SeedTarget, Pick>> = {};
  private listeners: (() => void)[] = [];

  get objects(): readonly PickObject[] {
    return this.objects_;
  }
  get activeId(): string | null {
    return this.active_;
  }
  seed(target: SeedTarget): Pick | undefined {
    return this.seeds_[target];
  }
  get pickCount(): number {
    return this.objects_.reduce((n, o) => n + o.picks.length, 0);
  }

  onChange(listener: () => void): void {
    this.listeners.push(listener);
  }
  private changed(): void {
    for (const l of this.listeners) l();
  }

  // A new, empty object ("P1", "P2", ... the lowest number not in use) that
  // receives the next picks.
  newObject(): PickObject {
    if (this.objects_.length >= MAX_OBJECTS) throw new Error(`at most ${MAX_OBJECTS} objects`);
    const used = new Set(this.objects_.map((o) => o.id));
    let n = 1;
    while (used.has(`P${n}`)) n++;
    // An empty active object is reused rather than left behind.
    const active = this.activeObject();
    if (active && active.picks.length === 0) return active;
    const object: PickObject = { id: `P${n}`, picks: [] };
    this.objects_.push(object);
    this.active_ = object.id;
    this.changed();
    return object;
  }

  setActive(id: string): void {
    if (!this.objects_.some((o) => o.id === id)) throw new Error(`no object ${id}`);
    this.active_ = id;
    this.changed();
  }

  private activeObject(): PickObject | undefined {
    return this.objects_.find((o) => o.id === this.active_);
  }

  // Adds a pick to the active object (a new one when there is none).
  addPipePick(pick: Pick): PickObject {
    const object = this.activeObject() ?? this.newObject();
    if (object.picks.length >= MAX_PICKS_PER_OBJECT) {
      throw new Error(`${object.id} already has ${MAX_PICKS_PER_OBJECT} picks (the server's limit): start a new object`);
    }
    object.picks.push(pick);
    this.changed();
    return object;
  }

  setSeed(target: SeedTarget, pick: Pick): void {
    this.seeds_[target] = pick;
    this.changed();
  }

  removePick(objectId: string, index: number): void {
    const object = this.objects_.find((o) => o.id === objectId);
    if (!object || index < 0 || index >= object.picks.length) return;
    object.picks.splice(index, 1);
    this.changed();
  }

  // Removes the most recent pick of the active object (Backspace).
  undo(): void {
    const object = this.activeObject();
    if (object && object.picks.length > 0) this.removePick(object.id, object.picks.length - 1);
  }

  removeObject(id: string): void {
    this.objects_ = this.objects_.filter((o) => o.id !== id);
    if (this.active_ === id) this.active_ = this.objects_.at(-1)?.id ?? null;
    this.changed();
  }

  clear(): void {
    this.objects_ = [];
    this.active_ = null;
    this.seeds_ = {};
    this.changed();
  }

  // fit_pipes seed groups: every object with at least one pick.
  fitPipesObjects(): { id: string; picks: Vec3[] }[] {
    const objects = this.objects_.filter((o) => o.picks.length > 0);
    if (objects.length === 0) throw new Error("pick at least one point on a pipe first");
    return objects.map((o) => ({ id: o.id, picks: o.picks.map((p) => p.global) }));
  }

  // measure's two seeds.
  measureSeeds(): { ground: Vec3; component: Vec3 } {
    const ground = this.seeds_.ground;
    const component = this.seeds_.component;
    if (!ground || !component) {
      throw new Error(`measure needs a ground and a component pick; missing: ${[!ground && "ground", !component && "component"].filter(Boolean).join(", ")}`);
    }
    return { ground: ground.global, component: component.global };
  }
}

// Global coordinates of a local point: added in double (JS numbers are).
export function toGlobal(origin: Vec3, local: Vec3): Vec3 {
  return [origin[0] + local[0], origin[1] + local[1], origin[2] + local[2]];
}
