// What the user sees when a call fails: the server's own reason (it names
// the field, file or id), with the gRPC status as the server said it.
import { RpcError } from "@protobuf-ts/runtime-rpc";

export class ApiError extends Error {
  constructor(
    readonly status: string,
    message: string,
    readonly method: string,
  ) {
    super(message);
    this.name = "ApiError";
  }
  get unauthenticated(): boolean {
    return this.status === "UNAUTHENTICATED";
  }
}

// Status names by their gRPC number: the gateway's trailers carry the number.
const STATUS_NAMES = [
  "OK", "CANCELLED", "UNKNOWN", "INVALID_ARGUMENT", "DEADLINE_EXCEEDED", "NOT_FOUND", "ALREADY_EXISTS",
  "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION", "ABORTED", "OUT_OF_RANGE",
  "UNIMPLEMENTED", "INTERNAL", "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED",
];

export function statusName(code: string): string {
  const n = Number(code);
  return Number.isInteger(n) && n >= 0 && n < STATUS_NAMES.length ? STATUS_NAMES[n] : code;
}

export function toApiError(error: unknown, method: string): ApiError {
  if (error instanceof ApiError) return error;
  if (error instanceof RpcError) {
    return new ApiError(statusName(error.code), decodeMessage(error.message), method);
  }
  if (error instanceof Error) {
    // fetch() itself failed: the server is down or the network dropped.
    return new ApiError("UNAVAILABLE", `${method}: ${error.message}`, method);
  }
  return new ApiError("UNKNOWN", `${method}: ${String(error)}`, method);
}

// grpc-message is percent-encoded on the wire; protobuf-ts passes it through.
function decodeMessage(message: string): string {
  try {
    return decodeURIComponent(message);
  } catch {
    return message;
  }
}
