// Jobs: the list with state and live progress (one WatchJob stream per
// unfinished job), and the selected job's details: stage, messages, the
// server's error reason, cancel, and its artifacts to download.
import { FINAL_STATES, type AsbuiltClient } from "../api/client";
import { JobState, JobType, MessageLevel, type Job, type JobEvent } from "../gen/asbuilt/v1/jobs";
import type { Artifact } from "../gen/asbuilt/v1/artifacts";
import { clear, h } from "./dom";
import * as fmt from "./format";

export const TYPE_LABEL: Record<number, string> = {
  [JobType.RECONSTRUCT]: "Reconstruct",
  [JobType.PREPROCESS]: "Preprocess",
  [JobType.SEGMENT]: "Segment",
  [JobType.FIT_PIPES]: "Fit pipes",
  [JobType.MEASURE]: "Measure",
  [JobType.BIM_UPDATE]: "BIM update",
};

const STATE_LABEL: Record<number, string> = {
  [JobState.QUEUED]: "queued",
  [JobState.RUNNING]: "running",
  [JobState.SUCCEEDED]: "succeeded",
  [JobState.FAILED]: "failed",
  [JobState.CANCELLED]: "cancelled",
};

export interface JobsPanelHooks {
  notify(message: string, kind?: "error" | "info"): void;
  datasetName(id: string): string;
  finished(job: Job): void;
  showResults(job: Job): void;
}

export function inputDataset(job: Job): string {
  const input = job.spec?.inputs[0]?.source;
  return input?.oneofKind === "datasetId" ? input.datasetId : "";
}

export function applyEvent(job: Job, e: JobEvent): void {
  job.state = e.state || job.state;
  job.stage = e.stage;
  job.fraction = e.fraction;
  job.messages.push(...e.newMessages);
  if (job.messages.length > 500) job.messages.splice(0, job.messages.length - 500);
  if (e.error) job.error = e.error;
  if (e.artifacts.length) job.artifacts = e.artifacts;
}

export class JobsPanel {
  readonly element: HTMLElement;
  readonly detail: HTMLElement;
  private readonly list: HTMLElement;
  private readonly jobs = new Map<string, Job>();
  private readonly watching = new Map<string, AbortController>();
  selectedId: string | null = null;

  constructor(
    private client: AsbuiltClient,
    private readonly hooks: JobsPanelHooks,
  ) {
    this.list = h("div", { class: "list", "data-testid": "job-list" });
    this.element = h(
      "section",
      { class: "panel jobs" },
      h("header", { class: "panel-head" }, h("h2", {}, "Jobs"), h("button", { class: "icon-btn", title: "Refresh", onclick: () => void this.refresh() }, "⟳")),
      this.list,
    );
    this.detail = h("div", { class: "job-detail", "data-testid": "job-detail" });
  }

  setClient(client: AsbuiltClient): void {
    for (const a of this.watching.values()) a.abort();
    this.watching.clear();
    this.client = client;
  }

  job(id: string): Job | undefined {
    return this.jobs.get(id);
  }

  async refresh(): Promise<void> {
    try {
      const jobs = await this.client.listJobs();
      for (const j of jobs) {
        const known = this.jobs.get(j.id);
        if (!known || !this.watching.has(j.id)) this.jobs.set(j.id, j);
        if (!FINAL_STATES.has(j.state)) this.watch(j.id);
      }
      this.render();
    } catch (e) {
      this.hooks.notify((e as Error).message, "error");
    }
  }

  // A job just submitted: shown at once and watched.
  add(job: Job): void {
    this.jobs.set(job.id, job);
    this.select(job.id);
    this.watch(job.id);
  }

  private watch(id: string): void {
    if (this.watching.has(id)) return;
    const abort = new AbortController();
    this.watching.set(id, abort);
    void (async () => {
      try {
        for await (const event of this.client.watchJob(id, abort.signal)) {
          const job = this.jobs.get(id);
          if (!job) break;
          applyEvent(job, event);
          this.renderSoon();
          if (FINAL_STATES.has(event.state)) {
            const full = await this.client.getJob(id).catch(() => job);
            this.jobs.set(id, full);
            this.render();
            this.hooks.finished(full);
            break;
          }
        }
      } catch (e) {
        if (!abort.signal.aborted) this.hooks.notify(`Watching ${id}: ${(e as Error).message}`, "error");
      } finally {
        this.watching.delete(id);
      }
    })();
  }

  private renderQueued = false;
  private renderSoon(): void {
    if (this.renderQueued) return;
    this.renderQueued = true;
    requestAnimationFrame(() => {
      this.renderQueued = false;
      this.render();
    });
  }

  select(id: string | null): void {
    this.selectedId = id;
    this.render();
    const job = id ? this.jobs.get(id) : undefined;
    if (job && job.state === JobState.SUCCEEDED) this.hooks.showResults(job);
  }

  private sorted(): Job[] {
    return [...this.jobs.values()].sort((a, b) => Number(b.createTime?.seconds ?? 0) - Number(a.createTime?.seconds ?? 0) || b.id.localeCompare(a.id));
  }

  render(): void {
    clear(this.list);
    const jobs = this.sorted();
    if (jobs.length === 0) this.list.append(h("div", { class: "empty" }, "No jobs yet. Pick points on a pipe and press Enter."));
    for (const j of jobs) this.list.append(this.row(j));
    this.renderDetail();
  }

  private row(j: Job): HTMLElement {
    const pct = Math.round(j.fraction * 100);
    const running = j.state === JobState.RUNNING || j.state === JobState.QUEUED;
    const row = h(
      "div",
      { class: `row job${j.id === this.selectedId ? " selected" : ""}`, "data-testid": "job-row", "data-id": j.id, "data-state": STATE_LABEL[j.state] ?? "" },
      h(
        "div",
        { class: "row-main" },
        h("div", { class: "row-title" }, TYPE_LABEL[j.type] ?? "Job", h("span", { class: "row-dim" }, ` · ${this.hooks.datasetName(inputDataset(j))}`)),
        running
          ? h("div", { class: "bar small" }, h("div", { class: "bar-fill", style: `width:${pct}%` }))
          : h("div", { class: "row-sub" }, [fmt.time(j.createTime), fmt.duration(j.startTime, j.finishTime)].filter(Boolean).join(" · ")),
        running ? h("div", { class: "row-sub" }, `${j.stage || "waiting"} · ${pct} %`) : null,
      ),
      h("span", { class: `chip state-${STATE_LABEL[j.state]}` }, STATE_LABEL[j.state] ?? "?"),
    );
    row.addEventListener("click", () => this.select(j.id));
    return row;
  }

  private renderDetail(): void {
    clear(this.detail);
    const j = this.selectedId ? this.jobs.get(this.selectedId) : undefined;
    if (!j) {
      this.detail.append(h("div", { class: "empty" }, "Select a job to see its progress, messages and files."));
      return;
    }
    const pct = Math.round(j.fraction * 100);
    const final = FINAL_STATES.has(j.state);
    const cancel = h("button", { class: "btn small", "data-testid": "cancel-job" }, "Cancel");
    cancel.addEventListener("click", () => void this.cancel(j.id));
    this.detail.append(
      h("div", { class: "detail-head" }, h("div", {}, h("div", { class: "detail-title" }, `${TYPE_LABEL[j.type] ?? "Job"}${j.spec?.name ? ` · ${j.spec.name}` : ""}`), h("div", { class: "id" }, j.id)), h("span", { class: `chip state-${STATE_LABEL[j.state]}`, "data-testid": "job-state" }, STATE_LABEL[j.state] ?? "?")),
      h("div", { class: "bar" }, h("div", { class: `bar-fill${final ? "" : " live"}`, style: `width:${final && j.state === JobState.SUCCEEDED ? 100 : pct}%`, "data-testid": "job-progress" })),
      h("div", { class: "row-sub" }, final ? `${STATE_LABEL[j.state]} after ${fmt.duration(j.startTime, j.finishTime) || "—"} · started ${fmt.time(j.startTime)}` : `${j.stage || "waiting for a worker"} · ${pct} %`),
    );
    if (!final) this.detail.append(h("div", { class: "detail-actions" }, cancel));
    if (j.error && j.state !== JobState.SUCCEEDED) {
      this.detail.append(h("div", { class: "error-box", "data-testid": "job-error" }, h("strong", {}, j.error.stage ? `${j.error.stage}: ` : ""), j.error.reason));
    }
    if (j.artifacts.length) this.detail.append(h("h3", {}, "Files"), this.artifactList(j));
    const messages = h("div", { class: "messages" });
    for (const m of j.messages.slice(-60)) {
      messages.append(h("div", { class: `msg level-${MessageLevel[m.level]?.toLowerCase()}` }, h("div", { class: "msg-head" }, h("span", { class: "msg-time" }, fmt.time(m.time)), h("span", { class: "msg-stage" }, m.stage)), h("div", { class: "msg-text" }, m.text)));
    }
    if (j.messages.length) this.detail.append(h("h3", {}, "Messages"), messages);
    messages.scrollTop = messages.scrollHeight;
  }

  private artifactList(j: Job): HTMLElement {
    const list = h("div", { class: "artifacts" });
    for (const a of j.artifacts) {
      const button = h("button", { class: "artifact", "data-testid": "artifact", "data-name": a.name, title: `${a.mediaType}\nSHA-256 ${a.sha256}` }, h("span", { class: "artifact-name" }, a.name), h("span", { class: "row-dim" }, fmt.bytes(a.sizeBytes)));
      button.addEventListener("click", () => void this.download(a));
      list.append(button);
    }
    return list;
  }

  private async download(a: Artifact): Promise<void> {
    try {
      const data = await this.client.downloadArtifact(a.jobId, a.name);
      const url = URL.createObjectURL(new Blob([data as BlobPart], { type: a.mediaType || "application/octet-stream" }));
      const link = h("a", { href: url, download: a.name });
      document.body.append(link);
      link.click();
      link.remove();
      setTimeout(() => URL.revokeObjectURL(url), 30_000);
    } catch (e) {
      this.hooks.notify(`Download of ${a.name}: ${(e as Error).message}`, "error");
    }
  }

  private async cancel(id: string): Promise<void> {
    try {
      const job = await this.client.cancelJob(id);
      const known = this.jobs.get(id);
      if (known) known.state = job.state;
      this.render();
    } catch (e) {
      this.hooks.notify((e as Error).message, "error");
    }
  }
}
