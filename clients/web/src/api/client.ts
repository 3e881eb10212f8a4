// The dashboard's one door to asbuiltd: typed calls over the server's own
// gRPC-web endpoint (protobuf-ts's fetch transport, generated clients), the
// bearer token on every call, and every failure as an ApiError carrying the
// server's reason.
import { GrpcWebFetchTransport } from "@protobuf-ts/grpcweb-transport";
import { RpcError, type RpcOptions, type ServerStreamingCall } from "@protobuf-ts/runtime-rpc";
import { ArtifactServiceClient } from "../gen/asbuilt/v1/artifacts.client";
import type { Artifact } from "../gen/asbuilt/v1/artifacts";
import { DatasetServiceClient } from "../gen/asbuilt/v1/datasets.client";
import { DatasetKind, type Dataset, type UploadStatus } from "../gen/asbuilt/v1/datasets";
import { HealthServiceClient } from "../gen/asbuilt/v1/health.client";
import { JobServiceClient } from "../gen/asbuilt/v1/jobs.client";
import { JobState, JobType, SeedRole, type Job, type JobEvent, type SeedGroup } from "../gen/asbuilt/v1/jobs";
import { BimUpdateParams, JobParams } from "../gen/asbuilt/v1/job_params";
import { ViewServiceClient } from "../gen/asbuilt/v1/views.client";
import type { ViewIndex, ViewTile } from "../gen/asbuilt/v1/views";
import { toApiError } from "./errors";

export type Vec3 = [number, number, number];

export interface ClientOptions {
  baseUrl: string;          // "" = the page's own origin
  token?: string;           // bearer secret; empty = none
  fetch?: typeof fetch;     // tests inject one
}

// fetch() rejects when the connection fails (server down, network dropped):
// that is UNAVAILABLE, worth a retry, not an INTERNAL error.
function networkErrorsAsUnavailable(f: typeof fetch): typeof fetch {
  return async (input, init) => {
    try {
      return await f(input, init);
    } catch (e) {
      if (init?.signal?.aborted) throw e;
      throw new RpcError(`connection failed: ${(e as Error).message}`, "UNAVAILABLE");
    }
  };
}

export const FINAL_STATES = new Set([JobState.SUCCEEDED, JobState.FAILED, JobState.CANCELLED]);

export class AsbuiltClient {
  private readonly datasets: DatasetServiceClient;
  private readonly jobs: JobServiceClient;
  private readonly artifacts: ArtifactServiceClient;
  private readonly views: ViewServiceClient;
  private readonly health: HealthServiceClient;
  private readonly token: string;

  constructor(options: ClientOptions) {
    this.token = options.token ?? "";
    const transport = new GrpcWebFetchTransport({
      baseUrl: options.baseUrl || globalThis.location?.origin || "",
      format: "binary",
      fetch: networkErrorsAsUnavailable(options.fetch ?? ((...a: Parameters<typeof fetch>) => globalThis.fetch(...a))),
    });
    this.datasets = new DatasetServiceClient(transport);
    this.jobs = new JobServiceClient(transport);
    this.artifacts = new ArtifactServiceClient(transport);
    this.views = new ViewServiceClient(transport);
    this.health = new HealthServiceClient(transport);
  }

  private options(abort?: AbortSignal): RpcOptions {
    const meta: Record<string, string> = {};
    if (this.token) meta.authorization = `Bearer ${this.token}`;
    return { meta, abort };
  }

  private async call<T>(method: string, run: (o: RpcOptions) => { response: Promise<T> }): Promise<T> {
    try {
      return await run(this.options()).response;
    } catch (e) {
      throw toApiError(e, method);
    }
  }

  private async *stream<T extends object>(
    method: string,
    run: (o: RpcOptions) => ServerStreamingCall<object, T>,
    abort?: AbortSignal,
  ): AsyncGenerator<T> {
    try {
      const call = run(this.options(abort));
      for await (const message of call.responses) yield message;
      await call.status;
    } catch (e) {
      throw toApiError(e, method);
    }
  }

  // ---- health ----
  async version(): Promise<string> {
    const r = await this.call("Check", (o) => this.health.check({}, o));
    return r.version;
  }

  // ---- datasets ----
  async listDatasets(): Promise<Dataset[]> {
    const all: Dataset[] = [];
    let pageToken = "";
    do {
      const r = await this.call("ListDatasets", (o) =>
        this.datasets.listDatasets({ pageSize: 200, pageToken, kind: 0, namePrefix: "" }, o),
      );
      all.push(...r.datasets);
      pageToken = r.nextPageToken;
    } while (pageToken);
    return all;
  }
  deleteDataset(id: string): Promise<unknown> {
    return this.call("DeleteDataset", (o) => this.datasets.deleteDataset({ id }, o));
  }
  createUpload(name: string, kind: DatasetKind, totalSize: number): Promise<UploadStatus> {
    return this.call("CreateUpload", (o) =>
      this.datasets.createUpload({ header: { name, kind, totalSize, sha256: "", uploadId: "" } }, o),
    );
  }
  uploadChunk(uploadId: string, offset: number, data: Uint8Array): Promise<UploadStatus> {
    return this.call("UploadChunk", (o) =>
      this.datasets.uploadChunk({ uploadId, chunk: { offset, data, totalSize: 0 } }, o),
    );
  }
  uploadStatus(uploadId: string): Promise<UploadStatus> {
    return this.call("GetUploadStatus", (o) => this.datasets.getUploadStatus({ uploadId }, o));
  }

  // ---- jobs ----
  async listJobs(pageSize = 100): Promise<Job[]> {
    const r = await this.call("ListJobs", (o) => this.jobs.listJobs({ pageSize, pageToken: "", state: 0, type: 0 }, o));
    return r.jobs;
  }
  getJob(id: string): Promise<Job> {
    return this.call("GetJob", (o) => this.jobs.getJob({ id }, o));
  }
  cancelJob(id: string): Promise<Job> {
    return this.call("CancelJob", (o) => this.jobs.cancelJob({ id }, o));
  }
  watchJob(id: string, abort?: AbortSignal): AsyncGenerator<JobEvent> {
    return this.stream("WatchJob", (o) => this.jobs.watchJob({ id }, o), abort);
  }
  submitFitPipes(datasetId: string, objects: { id: string; picks: Vec3[] }[], name = ""): Promise<Job> {
    const seeds: SeedGroup[] = objects.map((ob) => ({
      objectId: ob.id,
      role: SeedRole.OBJECT,
      points: ob.picks.map(([x, y, z]) => ({ x, y, z })),
    }));
    return this.submit(JobType.FIT_PIPES, datasetId, seeds, name);
  }
  submitMeasure(datasetId: string, ground: Vec3, component: Vec3, name = ""): Promise<Job> {
    const seed = (objectId: string, role: SeedRole, [x, y, z]: Vec3): SeedGroup => ({
      objectId,
      role,
      points: [{ x, y, z }],
    });
    return this.submit(
      JobType.MEASURE,
      datasetId,
      [seed("ground", SeedRole.GROUND, ground), seed("component", SeedRole.COMPONENT, component)],
      name,
    );
  }
  // bim_update: the open scan against a design model dataset (IFC), defaults otherwise.
  submitBimUpdate(scanId: string, designId: string, name = ""): Promise<Job> {
    const bimUpdate = BimUpdateParams.create({ design: { source: { oneofKind: "datasetId", datasetId: designId } } });
    return this.submit(JobType.BIM_UPDATE, scanId, [], name, JobParams.create({ params: { oneofKind: "bimUpdate", bimUpdate } }));
  }
  private submit(type: JobType, datasetId: string, seeds: SeedGroup[], name: string, params?: JobParams): Promise<Job> {
    return this.call("SubmitJob", (o) =>
      this.jobs.submitJob(
        { type, params, inputs: [{ source: { oneofKind: "datasetId", datasetId } }], seeds, priority: 0, name },
        o,
      ),
    );
  }

  // ---- artifacts ----
  async listArtifacts(jobId: string): Promise<Artifact[]> {
    const r = await this.call("ListArtifacts", (o) => this.artifacts.listArtifacts({ jobId }, o));
    return r.artifacts;
  }
  // The whole artifact, its chunks checked to continue one another.
  async downloadArtifact(jobId: string, name: string): Promise<Uint8Array> {
    const parts: Uint8Array[] = [];
    let size = 0;
    for await (const chunk of this.stream("DownloadArtifact", (o) =>
      this.artifacts.downloadArtifact({ jobId, name, offset: 0 }, o),
    )) {
      if (chunk.offset !== size) {
        throw toApiError(new Error(`chunk at byte ${chunk.offset}, expected ${size}`), "DownloadArtifact");
      }
      parts.push(chunk.data);
      size += chunk.data.length;
    }
    const out = new Uint8Array(size);
    let at = 0;
    for (const p of parts) {
      out.set(p, at);
      at += p.length;
    }
    return out;
  }

  // ---- views ----
  viewIndex(datasetId: string): Promise<ViewIndex> {
    return this.call("GetViewIndex", (o) => this.views.getViewIndex({ datasetId }, o));
  }
  viewTiles(datasetId: string, tiles: number[], abort?: AbortSignal): AsyncGenerator<ViewTile> {
    return this.stream("GetViewTiles", (o) => this.views.getViewTiles({ datasetId, tiles }, o), abort);
  }
}
