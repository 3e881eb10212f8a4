// Picks: the objects the picks are grouped into (the active one receives
// new picks), the two measure seeds, and the submit buttons.
import type { PickGroups } from "../picks/pick_groups";
import { clear, h } from "./dom";

export interface PicksPanelHooks {
  fitPipes(): void;
  measure(): void;
  bimUpdate(designId: string): void;
  seedMode(target: "ground" | "component"): void;
}

const fmtVec = (v: readonly number[]) => v.map((x) => x.toFixed(3)).join(", ");

export class PicksPanel {
  readonly element: HTMLElement;
  private readonly body: HTMLElement;
  private readonly footer: HTMLElement;
  private designs: { id: string; name: string }[] = [];
  private readonly designSelect = h("select", { class: "select", "data-testid": "bim-design", title: "Design model (IFC) to compare the open scan with" });

  constructor(
    private readonly picks: PickGroups,
    private readonly hooks: PicksPanelHooks,
  ) {
    this.body = h("div", { class: "picks-body" });
    const newObject = h("button", { class: "btn small", title: "New object (N)", "data-testid": "new-object" }, "+ Object");
    newObject.addEventListener("click", () => picks.newObject());
    this.footer = h("div", { class: "picks-footer" });
    this.element = h(
      "section",
      { class: "panel picks" },
      h("header", { class: "panel-head" }, h("h2", {}, "Seed picks"), newObject),
      this.body,
      this.footer,
    );
    picks.onChange(() => this.render());
    this.render();
  }

  render(): void {
    clear(this.body);
    const objects = this.picks.objects;
    if (objects.length === 0) {
      this.body.append(h("div", { class: "empty" }, "Press P and click on a pipe. Several picks on one pipe make one fit; N starts the next pipe."));
    }
    for (const o of objects) {
      const active = o.id === this.picks.activeId;
      const remove = h("button", { class: "icon-btn danger", title: `Remove ${o.id}` }, "✕");
      remove.addEventListener("click", (e) => {
        e.stopPropagation();
        this.picks.removeObject(o.id);
      });
      const item = h(
        "div",
        { class: `object${active ? " active" : ""}`, "data-testid": "pick-object", "data-id": o.id, "data-picks": o.picks.length },
        h("div", { class: "object-head" }, h("span", { class: "swatch", style: `background:${objectColorCss(o.id)}` }), h("strong", {}, o.id), h("span", { class: "row-dim" }, `${o.picks.length} pick${o.picks.length === 1 ? "" : "s"}`), remove),
      );
      for (const p of o.picks.slice(-4)) item.append(h("div", { class: "mono pick" }, fmtVec(p.global)));
      if (o.picks.length > 4) item.append(h("div", { class: "row-dim" }, `… ${o.picks.length - 4} more`));
      item.addEventListener("click", () => this.picks.setActive(o.id));
      this.body.append(item);
    }
    const seeds = h("div", { class: "seeds" });
    for (const target of ["ground", "component"] as const) {
      const s = this.picks.seed(target);
      const b = h("button", { class: "seed-btn", title: `Pick the ${target} seed (${target === "ground" ? "G" : "C"})` }, h("span", { class: `seed-dot seed-${target}` }), h("span", {}, target), h("span", { class: "mono row-dim" }, s ? fmtVec(s.global) : "not set"));
      b.addEventListener("click", () => this.hooks.seedMode(target));
      seeds.append(b);
    }
    const fit = h("button", { class: "btn primary", "data-testid": "submit-fit", disabled: this.picks.pickCount === 0, title: "Enter" }, "Fit pipes");
    fit.addEventListener("click", () => this.hooks.fitPipes());
    const measure = h("button", { class: "btn", "data-testid": "submit-measure", disabled: !(this.picks.seed("ground") && this.picks.seed("component")), title: "M" }, "Measure");
    measure.addEventListener("click", () => this.hooks.measure());
    this.body.append(h("h3", {}, "Measure seeds"), seeds);
    clear(this.footer);
    this.footer.append(h("div", { class: "submit-row" }, fit, measure));
    if (this.designs.length) {
      const update = h("button", { class: "btn", "data-testid": "submit-bim", title: "B: register the open scan to the design, match, correct, write the updated IFC" }, "Update BIM");
      update.addEventListener("click", () => this.hooks.bimUpdate(this.designSelect.value));
      this.footer.append(h("div", { class: "submit-row bim-row" }, this.designSelect, update));
    }
  }

  // The design models a bim_update can compare the open scan with.
  setDesigns(designs: { id: string; name: string }[]): void {
    const chosen = this.designSelect.value;
    this.designs = designs;
    clear(this.designSelect);
    for (const d of designs) this.designSelect.append(h("option", { value: d.id }, d.name));
    if (designs.some((d) => d.id === chosen)) this.designSelect.value = chosen;
    this.render();
  }

  get designId(): string | null {
    return this.designs.length ? this.designSelect.value : null;
  }
}

const PALETTE = [0xff9f43, 0x4dabf7, 0x69db7c, 0xf783ac, 0xffd43b, 0x9775fa, 0x3bc9db, 0xff6b6b];

export function objectColor(id: string): number {
  const n = Number(id.replace(/\D/g, "")) || [...id].reduce((a, c) => a + c.charCodeAt(0), 0);
  return PALETTE[(n - 1 + PALETTE.length) % PALETTE.length];
}

export function objectColorCss(id: string): string {
  return `#${objectColor(id).toString(16).padStart(6, "0")}`;
}
