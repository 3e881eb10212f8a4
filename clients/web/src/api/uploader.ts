// Resumable uploads from the browser: CreateUpload, then one UploadChunk per
// piece of the file. The upload id is remembered (localStorage) under the
// file's name, size and modification time, so after a dropped connection or
// a reload, dropping the same file again continues from the server's
// acknowledged offset instead of starting over.
import { DatasetKind, type Dataset } from "../gen/asbuilt/v1/datasets";
import type { AsbuiltClient } from "./client";
import { ApiError } from "./errors";

export const CHUNK_BYTES = 4 << 20; // the API's largest chunk (the gateway takes bodies up to 8 MiB)

export interface UploadSource {
  name: string;
  size: number;
  lastModified: number;
  slice(start: number, end: number): Blob;
}

export interface ResumeStore {
  get(key: string): string | null;
  set(key: string, value: string): void;
  remove(key: string): void;
}

// The browser's localStorage as a ResumeStore.
export const browserResumeStore = (): ResumeStore => ({
  get: (k) => localStorage.getItem(k),
  set: (k, v) => localStorage.setItem(k, v),
  remove: (k) => localStorage.removeItem(k),
});

export interface UploadProgress {
  sent: number;
  total: number;
  resumedFrom: number;  // > 0 when an earlier upload of this file was continued
  retrying?: string;    // why the last chunk is being retried
}

const KIND_BY_EXTENSION: Record<string, DatasetKind> = {
  ply: DatasetKind.POINT_CLOUD, las: DatasetKind.POINT_CLOUD, pcd: DatasetKind.POINT_CLOUD,
  xyz: DatasetKind.POINT_CLOUD, pts: DatasetKind.POINT_CLOUD, asc: DatasetKind.POINT_CLOUD,
  txt: DatasetKind.POINT_CLOUD, tar: DatasetKind.IMAGE_SET, zip: DatasetKind.IMAGE_SET,
  ifc: DatasetKind.DESIGN_MODEL, csv: DatasetKind.PIPE_CATALOG, json: DatasetKind.PIPE_CATALOG,
};

// The dataset kind a file's extension suggests; UNSPECIFIED when it says nothing.
export function kindFromName(name: string): DatasetKind {
  const ext = name.toLowerCase().split(".").pop() ?? "";
  return KIND_BY_EXTENSION[ext] ?? DatasetKind.UNSPECIFIED;
}

export function resumeKey(file: UploadSource): string {
  return `asbuilt.upload:${file.name}:${file.size}:${file.lastModified}`;
}

const MAX_RETRIES = 5;
// Statuses worth retrying: the connection, not the request, was the problem.
const TRANSIENT = new Set(["UNAVAILABLE", "DEADLINE_EXCEEDED", "ABORTED", "INTERNAL", "UNKNOWN"]);

export class Uploader {
  constructor(
    private readonly client: AsbuiltClient,
    private readonly store: ResumeStore,
    private readonly sleep: (ms: number) => Promise<void> = (ms) => new Promise((r) => setTimeout(r, ms)),
  ) {}

  async upload(
    file: UploadSource,
    kind: DatasetKind,
    onProgress: (p: UploadProgress) => void,
    abort?: AbortSignal,
  ): Promise<Dataset> {
    if (file.size === 0) throw new ApiError("INVALID_ARGUMENT", `${file.name}: the file is empty`, "CreateUpload");
    const key = resumeKey(file);
    let { uploadId, offset } = await this.resumeOrCreate(file, kind, key);
    const resumedFrom = offset;
    onProgress({ sent: offset, total: file.size, resumedFrom });
    let retries = 0;
    while (offset < file.size) {
      if (abort?.aborted) throw new ApiError("CANCELLED", `${file.name}: upload paused`, "UploadChunk");
      const end = Math.min(file.size, offset + CHUNK_BYTES);
      try {
        const data = new Uint8Array(await file.slice(offset, end).arrayBuffer());
        const status = await this.client.uploadChunk(uploadId, offset, data);
        offset = status.acknowledgedOffset;
        retries = 0;
        onProgress({ sent: offset, total: file.size, resumedFrom });
        if (status.complete && status.dataset) {
          this.store.remove(key);
          return status.dataset;
        }
      } catch (e) {
        const error = e as ApiError;
        if (!TRANSIENT.has(error.status) || ++retries > MAX_RETRIES) throw error;
        onProgress({ sent: offset, total: file.size, resumedFrom, retrying: error.message });
        await this.sleep(250 * 2 ** retries);
        // The chunk may have arrived before the connection dropped: ask.
        offset = await this.acknowledged(uploadId, offset);
      }
    }
    const final = await this.client.uploadStatus(uploadId);
    if (!final.complete || !final.dataset) {
      throw new ApiError("FAILED_PRECONDITION", `${file.name}: all bytes sent but the upload is not complete`, "GetUploadStatus");
    }
    this.store.remove(key);
    return final.dataset;
  }

  private async acknowledged(uploadId: string, fallback: number): Promise<number> {
    try {
      return (await this.client.uploadStatus(uploadId)).acknowledgedOffset;
    } catch {
      return fallback;
    }
  }

  private async resumeOrCreate(file: UploadSource, kind: DatasetKind, key: string) {
    const remembered = this.store.get(key);
    if (remembered) {
      try {
        const status = await this.client.uploadStatus(remembered);
        if (!status.complete && status.totalSize === file.size) {
          return { uploadId: remembered, offset: status.acknowledgedOffset };
        }
      } catch {
        // Expired, cancelled or another server: start a new upload.
      }
      this.store.remove(key);
    }
    const created = await this.client.createUpload(file.name, kind, file.size);
    this.store.set(key, created.uploadId);
    return { uploadId: created.uploadId, offset: created.acknowledgedOffset };
  }
}
