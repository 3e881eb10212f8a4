// Datasets: drag-and-drop (or U) uploads with progress, resumable; the list
// with each dataset's metadata; delete with confirmation.
import type { AsbuiltClient } from "../api/client";
import { ApiError } from "../api/errors";
import { kindFromName, Uploader, type UploadProgress } from "../api/uploader";
import { DatasetKind, type Dataset } from "../gen/asbuilt/v1/datasets";
import { clear, h } from "./dom";
import * as fmt from "./format";
import { confirmDialog } from "./modal";

const KIND_LABEL: Record<number, string> = {
  [DatasetKind.POINT_CLOUD]: "Cloud",
  [DatasetKind.IMAGE_SET]: "Images",
  [DatasetKind.DESIGN_MODEL]: "Design",
  [DatasetKind.PIPE_CATALOG]: "Catalog",
};

export interface DatasetsPanelHooks {
  open(dataset: Pick<Dataset, "id" | "name">): void;
  notify(message: string, kind?: "error" | "info"): void;
  uploaded(dataset: Dataset): void;
  listed?(datasets: readonly Dataset[]): void;  // after every refresh
}

export class DatasetsPanel {
  readonly element: HTMLElement;
  private readonly list: HTMLElement;
  private readonly uploads: HTMLElement;
  private readonly fileInput: HTMLInputElement;
  private readonly kindSelect: HTMLSelectElement;
  private datasets: Dataset[] = [];
  selectedId: string | null = null;

  constructor(
    private client: AsbuiltClient,
    private readonly uploader: () => Uploader,
    private readonly hooks: DatasetsPanelHooks,
  ) {
    this.fileInput = h("input", { type: "file", multiple: true, hidden: true, "data-testid": "file-input" });
    this.fileInput.addEventListener("change", () => {
      for (const f of Array.from(this.fileInput.files ?? [])) void this.upload(f);
      this.fileInput.value = "";
    });
    const drop = h(
      "div",
      { class: "dropzone", "data-testid": "dropzone" },
      h("div", { class: "dropzone-title" }, "Drop scans, image sets, IFC or catalogs"),
      h("div", { class: "dropzone-sub" }, "PLY · LAS · PCD · XYZ · TAR/ZIP · IFC · CSV — or ", h("a", { href: "#", onclick: (e: Event) => (e.preventDefault(), this.chooseFiles()) }, "browse"), " (U)"),
    );
    for (const t of ["dragenter", "dragover"]) drop.addEventListener(t, (e) => (e.preventDefault(), drop.classList.add("over")));
    for (const t of ["dragleave", "drop"]) drop.addEventListener(t, () => drop.classList.remove("over"));
    drop.addEventListener("drop", (e) => {
      e.preventDefault();
      for (const f of Array.from((e as DragEvent).dataTransfer?.files ?? [])) void this.upload(f);
    });
    this.kindSelect = h("select", { class: "select small", title: "Dataset kind of dropped files", "data-testid": "upload-kind" });
    for (const [value, label] of [["auto", "Kind from extension"], [String(DatasetKind.POINT_CLOUD), "Point cloud"], [String(DatasetKind.IMAGE_SET), "Image set (tar/zip)"], [String(DatasetKind.DESIGN_MODEL), "Design model (IFC, dimensions JSON)"], [String(DatasetKind.PIPE_CATALOG), "Pipe catalog (CSV/JSON)"]]) {
      this.kindSelect.append(h("option", { value }, label));
    }
    drop.append(h("div", { class: "dropzone-kind" }, this.kindSelect));
    this.kindSelect.addEventListener("click", (e) => e.stopPropagation());
    this.uploads = h("div", { class: "uploads" });
    this.list = h("div", { class: "list", "data-testid": "dataset-list" });
    this.element = h(
      "section",
      { class: "panel datasets" },
      h("header", { class: "panel-head" }, h("h2", {}, "Datasets"), h("button", { class: "icon-btn", title: "Refresh", onclick: () => void this.refresh() }, "⟳")),
      drop,
      this.fileInput,
      this.uploads,
      this.list,
    );
  }

  setClient(client: AsbuiltClient): void {
    this.client = client;
  }

  chooseFiles(): void {
    this.fileInput.click();
  }

  async refresh(): Promise<void> {
    try {
      this.datasets = await this.client.listDatasets();
      this.render();
      this.hooks.listed?.(this.datasets);
    } catch (e) {
      this.hooks.notify((e as Error).message, "error");
    }
  }

  dataset(id: string): Dataset | undefined {
    return this.datasets.find((d) => d.id === id);
  }

  async upload(file: File): Promise<void> {
    const chosen = this.kindSelect.value;
    const kind = chosen === "auto" ? kindFromName(file.name) : (Number(chosen) as DatasetKind);
    if (kind === DatasetKind.UNSPECIFIED) {
      this.hooks.notify(`${file.name}: unknown file type (expected .ply .las .pcd .xyz .tar .zip .ifc .csv .json); choose the kind above`, "error");
      return;
    }
    const bar = h("div", { class: "bar-fill" });
    const label = h("span", { class: "upload-pct" }, "0 %");
    const note = h("div", { class: "upload-note" }, "starting…");
    const row = h("div", { class: "upload", "data-testid": "upload-row" }, h("div", { class: "upload-name" }, h("span", {}, file.name), label), h("div", { class: "bar" }, bar), note);
    this.uploads.append(row);
    const started = performance.now();
    const show = (p: UploadProgress) => {
      const f = p.total > 0 ? p.sent / p.total : 0;
      bar.style.width = `${(f * 100).toFixed(1)}%`;
      label.textContent = `${Math.floor(f * 100)} %`;
      const rate = (p.sent - p.resumedFrom) / Math.max(0.001, (performance.now() - started) / 1000);
      note.textContent = p.retrying
        ? `connection problem, retrying: ${p.retrying}`
        : `${fmt.bytes(p.sent)} of ${fmt.bytes(p.total)} · ${fmt.bytes(rate)}/s${p.resumedFrom > 0 ? ` · resumed at ${fmt.bytes(p.resumedFrom)}` : ""}`;
    };
    try {
      const dataset = await this.uploader().upload(file, kind, show);
      row.classList.add("done");
      note.textContent = `stored as ${dataset.id}`;
      setTimeout(() => row.remove(), 2500);
      await this.refresh();
      this.hooks.uploaded(dataset);
    } catch (e) {
      row.classList.add("failed");
      const error = e as ApiError;
      note.textContent = `${error.message}${error.status === "UNAVAILABLE" ? " — drop the file again to resume" : ""}`;
      this.hooks.notify(`Upload of ${file.name} failed: ${error.message}`, "error");
    }
  }

  private async remove(d: Dataset): Promise<void> {
    const ok = await confirmDialog(`Delete ${d.name}?`, `Dataset ${d.id} (${fmt.bytes(d.sizeBytes)}) is removed from the server. Jobs that made results from it keep their artifacts.`, "Delete");
    if (!ok) return;
    try {
      await this.client.deleteDataset(d.id);
      this.hooks.notify(`Deleted ${d.name}`);
      await this.refresh();
    } catch (e) {
      this.hooks.notify((e as Error).message, "error");
    }
  }

  select(id: string | null): void {
    this.selectedId = id;
    this.render();
  }

  private render(): void {
    clear(this.list);
    if (this.datasets.length === 0) {
      this.list.append(h("div", { class: "empty" }, "No datasets yet. Drop a scan above."));
      return;
    }
    for (const d of this.datasets) this.list.append(this.row(d));
  }

  private row(d: Dataset): HTMLElement {
    const meta = d.metadata;
    const details: string[] = [];
    let tip = `${d.id}\nSHA-256 ${d.sha256}`;
    if (meta?.details.oneofKind === "pointCloud") {
      const pc = meta.details.pointCloud;
      details.push(`${fmt.count(pc.pointCount)} pts`);
      const b = pc.bounds;
      if (b?.min && b.max) {
        details.push(`${(b.max.x - b.min.x).toFixed(1)} × ${(b.max.y - b.min.y).toFixed(1)} × ${(b.max.z - b.min.z).toFixed(1)} m`);
        tip += `\nbounds ${b.min.x.toFixed(3)}, ${b.min.y.toFixed(3)}, ${b.min.z.toFixed(3)} … ${b.max.x.toFixed(3)}, ${b.max.y.toFixed(3)}, ${b.max.z.toFixed(3)}`;
      }
      if (pc.attributeNames.length) tip += `\nattributes ${pc.attributeNames.join(", ")}`;
      if (pc.crs) tip += `\nCRS ${pc.crs}`;
      if (pc.meanSpacing > 0) tip += `\nmean spacing ${fmt.millimetres(pc.meanSpacing)}`;
    } else if (meta?.details.oneofKind === "imageSet") {
      const is = meta.details.imageSet;
      details.push(`${is.imageCount} images`, `${is.imagesWithGps} with GPS`);
      if (is.width) details.push(`${is.width}×${is.height}`);
    } else if (meta?.details.oneofKind === "designModel") {
      const dm = meta.details.designModel;
      details.push(dm.schema, `${dm.pipeSegmentCount} pipe segments`);
    } else if (meta?.details.oneofKind === "pipeCatalog") {
      details.push(`${meta.details.pipeCatalog.sizeCount} sizes`);
    }
    details.push(fmt.bytes(d.sizeBytes));
    const isCloud = d.kind === DatasetKind.POINT_CLOUD;
    const del = h("button", { class: "icon-btn danger", title: "Delete dataset", "data-testid": "delete-dataset" }, "✕");
    del.addEventListener("click", (e) => {
      e.stopPropagation();
      void this.remove(d);
    });
    const row = h(
      "div",
      { class: `row${d.id === this.selectedId ? " selected" : ""}${isCloud ? " openable" : ""}`, title: tip, "data-testid": "dataset-row", "data-id": d.id },
      h("span", { class: `kind kind-${d.kind}` }, KIND_LABEL[d.kind] ?? "?"),
      h("div", { class: "row-main" }, h("div", { class: "row-title" }, d.name), h("div", { class: "row-sub" }, details.join(" · "))),
      h("span", { class: "row-time" }, fmt.time(d.createTime)),
      del,
    );
    if (isCloud) row.addEventListener("click", () => this.hooks.open(d));
    return row;
  }
}
