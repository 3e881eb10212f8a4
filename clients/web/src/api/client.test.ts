import { describe, expect, it } from "vitest";
import { DataChunk } from "../gen/asbuilt/v1/common";
import { CreateUploadRequest, DatasetKind, UploadChunkRequest, UploadStatus } from "../gen/asbuilt/v1/datasets";
import { DownloadArtifactRequest } from "../gen/asbuilt/v1/artifacts";
import { Job, JobEvent, JobState, JobType, SeedRole, SubmitJobRequest, WatchJobRequest } from "../gen/asbuilt/v1/jobs";
import { AsbuiltClient } from "./client";
import { ApiError } from "./errors";
import { fakeGateway } from "./grpc_web_fake";
import { Uploader, type ResumeStore } from "./uploader";

const memoryStore = (): ResumeStore & { data: Map<string, string> } => {
  const data = new Map<string, string>();
  return { data, get: (k) => data.get(k) ?? null, set: (k, v) => void data.set(k, v), remove: (k) => void data.delete(k) };
};

describe("AsbuiltClient over gRPC-web", () => {
  it("frames the request, sends the token and decodes the response", async () => {
    const gw = fakeGateway(() => ({ messages: [Job.toBinary(Job.create({ id: "job_1", type: JobType.FIT_PIPES, state: JobState.QUEUED }))] }));
    const client = new AsbuiltClient({ baseUrl: "http://127.0.0.1:8080", token: "s3cret", fetch: gw.fetch });
    const job = await client.submitFitPipes("ds_1", [{ id: "P1", picks: [[500001.25, 4000002.5, 103.1]] }], "fit");
    expect(job.id).toBe("job_1");
    const [call] = gw.calls;
    expect(call.url).toBe("http://127.0.0.1:8080/asbuilt.v1.JobService/SubmitJob");
    expect(call.headers["content-type"]).toBe("application/grpc-web+proto");
    expect(call.headers.authorization).toBe("Bearer s3cret");
    const sent = SubmitJobRequest.fromBinary(call.request);
    expect(sent.type).toBe(JobType.FIT_PIPES);
    expect(sent.inputs[0].source).toEqual({ oneofKind: "datasetId", datasetId: "ds_1" });
    expect(sent.seeds[0]).toEqual({ objectId: "P1", role: SeedRole.OBJECT, points: [{ x: 500001.25, y: 4000002.5, z: 103.1 }] });
  });

  it("submits bim_update with the scan as input and the design in its params", async () => {
    const gw = fakeGateway(() => ({ messages: [Job.toBinary(Job.create({ id: "job_2", type: JobType.BIM_UPDATE, state: JobState.QUEUED }))] }));
    const client = new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch });
    expect((await client.submitBimUpdate("ds_scan", "ds_design", "bim update")).id).toBe("job_2");
    const sent = SubmitJobRequest.fromBinary(gw.calls[0].request);
    expect(sent.type).toBe(JobType.BIM_UPDATE);
    expect(sent.inputs[0].source).toEqual({ oneofKind: "datasetId", datasetId: "ds_scan" });
    expect(sent.seeds).toEqual([]);
    expect(sent.params?.params.oneofKind).toBe("bimUpdate");
    const params = sent.params!.params as { oneofKind: "bimUpdate"; bimUpdate: { design?: { source: unknown }; voxelSize: number } };
    expect(params.bimUpdate.design?.source).toEqual({ oneofKind: "datasetId", datasetId: "ds_design" });
    expect(params.bimUpdate.voxelSize).toBe(0);  // the server's default
    expect(sent.name).toBe("bim update");
  });

  it("sends no authorization header without a token", async () => {
    const gw = fakeGateway(() => ({ messages: [Job.toBinary(Job.create({ id: "job_1" }))] }));
    await new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }).getJob("job_1");
    expect(gw.calls[0].headers.authorization).toBeUndefined();
  });

  it("gives the server's reason and status for a trailers-only failure", async () => {
    const gw = fakeGateway(() => ({ trailersOnly: { status: 3, message: "params.fit_pipes.snap_tolerance: must be >= 0 (m), got -1" } }));
    const client = new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch });
    const e = await client.getJob("job_1").catch((x) => x);
    expect(e).toBeInstanceOf(ApiError);
    expect(e.status).toBe("INVALID_ARGUMENT");
    expect(e.message).toBe("params.fit_pipes.snap_tolerance: must be >= 0 (m), got -1");
  });

  it("flags UNAUTHENTICATED so the page can ask for a token", async () => {
    const gw = fakeGateway(() => ({ trailersOnly: { status: 16, message: "a valid API token is required" } }));
    const e = await new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }).listJobs().catch((x) => x);
    expect(e.unauthenticated).toBe(true);
  });

  it("reports a dropped connection as UNAVAILABLE", async () => {
    const gw = fakeGateway(() => ({ networkError: "Failed to fetch" }));
    const e = await new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }).getJob("j").catch((x) => x);
    expect(e.status).toBe("UNAVAILABLE");
    expect(e.message).toContain("Failed to fetch");
  });

  it("streams WatchJob events in order and ends with the final one", async () => {
    const events = [
      JobEvent.create({ jobId: "j", state: JobState.RUNNING, stage: "normals", fraction: 0.2 }),
      JobEvent.create({ jobId: "j", state: JobState.RUNNING, stage: "fit", fraction: 0.7 }),
      JobEvent.create({ jobId: "j", state: JobState.SUCCEEDED, fraction: 1 }),
    ];
    const gw = fakeGateway(() => ({ messages: events.map((e) => JobEvent.toBinary(e)) }));
    const client = new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch });
    const got: JobEvent[] = [];
    for await (const e of client.watchJob("j")) got.push(e);
    expect(got.map((e) => [e.stage, e.fraction])).toEqual([["normals", 0.2], ["fit", 0.7], ["", 1]]);
    expect(WatchJobRequest.fromBinary(gw.calls[0].request).id).toBe("j");
  });

  it("fails a stream whose trailer carries an error after some messages", async () => {
    const gw = fakeGateway(() => ({ messages: [JobEvent.toBinary(JobEvent.create({ state: JobState.RUNNING }))], status: 14, message: "server shutting down: watch again after it restarts" }));
    const client = new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch });
    let n = 0;
    const e = await (async () => {
      for await (const _ of client.watchJob("j")) n++;
    })().catch((x) => x);
    expect(n).toBe(1);
    expect(e.status).toBe("UNAVAILABLE");
    expect(e.message).toContain("watch again");
  });

  it("joins artifact chunks and refuses a gap", async () => {
    const chunks = [DataChunk.create({ offset: 0, data: new Uint8Array([1, 2, 3]) }), DataChunk.create({ offset: 3, data: new Uint8Array([4]) })];
    const gw = fakeGateway(() => ({ messages: chunks.map((c) => DataChunk.toBinary(c)) }));
    const client = new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch });
    expect(Array.from(await client.downloadArtifact("j", "pipes.step"))).toEqual([1, 2, 3, 4]);
    expect(DownloadArtifactRequest.fromBinary(gw.calls[0].request)).toMatchObject({ jobId: "j", name: "pipes.step" });
    const broken = fakeGateway(() => ({ messages: [DataChunk.toBinary(DataChunk.create({ offset: 5, data: new Uint8Array([1]) }))] }));
    const e = await new AsbuiltClient({ baseUrl: "http://h", fetch: broken.fetch }).downloadArtifact("j", "x").catch((x) => x);
    expect(e.message).toContain("chunk at byte 5, expected 0");
  });
});

// A server keeping one upload: acknowledges chunks that continue it.
function uploadServer(options: { dropEvery?: number; expected: number }) {
  let acknowledged = 0;
  let chunkCalls = 0;
  const status = (complete = false) =>
    UploadStatus.toBinary(UploadStatus.create({ uploadId: "up_1", acknowledgedOffset: acknowledged, totalSize: options.expected, complete, dataset: complete ? { id: "ds_9", name: "scan.ply", kind: DatasetKind.POINT_CLOUD, sizeBytes: options.expected, sha256: "", metadata: undefined, provenance: undefined, createTime: undefined } : undefined }));
  return fakeGateway((call) => {
    if (call.url.endsWith("/CreateUpload")) {
      expect(CreateUploadRequest.fromBinary(call.request).header?.totalSize).toBe(options.expected);
      return { messages: [status()] };
    }
    if (call.url.endsWith("/GetUploadStatus")) return { messages: [status(acknowledged === options.expected)] };
    const r = UploadChunkRequest.fromBinary(call.request);
    chunkCalls++;
    if (r.chunk!.offset > acknowledged) return { trailersOnly: { status: 9, message: `next expected offset ${acknowledged}` } };
    acknowledged = Math.max(acknowledged, r.chunk!.offset + r.chunk!.data.length);
    // The chunk is stored, but the answer is lost: the client must ask where to resume.
    if (options.dropEvery && chunkCalls % options.dropEvery === 0) return { networkError: "connection reset" };
    return { messages: [status(acknowledged === options.expected)] };
  });
}

const fileOf = (size: number) => {
  const bytes = new Uint8Array(size).map((_, i) => i % 251);
  const blob = new Blob([bytes]);
  return { name: "scan.ply", size, lastModified: 1700000000000, slice: (a: number, b: number) => blob.slice(a, b) };
};

describe("Uploader", () => {
  const noSleep = () => Promise.resolve();

  it("uploads in chunks with progress and forgets the resume record at the end", async () => {
    const size = 9 * 1024 * 1024 + 17;
    const gw = uploadServer({ expected: size });
    const store = memoryStore();
    const progress: number[] = [];
    const ds = await new Uploader(new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }), store, noSleep).upload(fileOf(size), DatasetKind.POINT_CLOUD, (p) => progress.push(p.sent));
    expect(ds.id).toBe("ds_9");
    expect(progress.at(-1)).toBe(size);
    expect(progress.length).toBeGreaterThanOrEqual(4);
    expect(store.data.size).toBe(0);
  });

  it("survives dropped answers by asking the server where to continue", async () => {
    const size = 13 * 1024 * 1024;
    const gw = uploadServer({ expected: size, dropEvery: 2 });
    const ds = await new Uploader(new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }), memoryStore(), noSleep).upload(fileOf(size), DatasetKind.POINT_CLOUD, () => {});
    expect(ds.id).toBe("ds_9");
    expect(gw.calls.filter((c) => c.url.endsWith("/GetUploadStatus")).length).toBeGreaterThan(0);
  });

  it("resumes a remembered upload from the acknowledged offset (after a reload)", async () => {
    const size = 6 * 1024 * 1024;
    const gw = uploadServer({ expected: size });
    const client = new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch });
    const store = memoryStore();
    const abort = new AbortController();
    // The first page load sends one chunk, then the page goes away.
    const first = new Uploader(client, store, noSleep).upload(fileOf(size), DatasetKind.POINT_CLOUD, (p) => p.sent > 0 && abort.abort(), abort.signal);
    await expect(first).rejects.toThrow("upload paused");
    expect(store.data.size).toBe(1);
    const resumed: number[] = [];
    const ds = await new Uploader(client, store, noSleep).upload(fileOf(size), DatasetKind.POINT_CLOUD, (p) => resumed.push(p.resumedFrom));
    expect(ds.id).toBe("ds_9");
    expect(resumed[0]).toBe(4 * 1024 * 1024);
    expect(gw.calls.filter((c) => c.url.endsWith("/CreateUpload"))).toHaveLength(1);
  });

  it("does not retry a request the server refused", async () => {
    const gw = fakeGateway((call) => (call.url.endsWith("/CreateUpload") ? { trailersOnly: { status: 8, message: "quota exceeded: 1 GiB left" } } : { networkError: "x" }));
    const e = await new Uploader(new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }), memoryStore(), noSleep).upload(fileOf(10), DatasetKind.POINT_CLOUD, () => {}).catch((x) => x);
    expect(e.status).toBe("RESOURCE_EXHAUSTED");
    expect(gw.calls).toHaveLength(1);
  });

  it("refuses an empty file before calling the server", async () => {
    const gw = fakeGateway(() => ({ networkError: "unused" }));
    await expect(new Uploader(new AsbuiltClient({ baseUrl: "http://h", fetch: gw.fetch }), memoryStore(), noSleep).upload(fileOf(0), DatasetKind.POINT_CLOUD, () => {})).rejects.toThrow("the file is empty");
  });
});
