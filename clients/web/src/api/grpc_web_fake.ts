// A fake asbuiltd gateway for component tests: a fetch() that answers
// gRPC-web calls with hand-made frames (not the transport's own framing
// code), so the tests check the client against the wire format itself.
export interface FakeCall {
  url: string;
  headers: Record<string, string>;
  request: Uint8Array; // the one message of the request frame
}

export type Answer =
  | { messages: Uint8Array[]; status?: number; message?: string }
  | { trailersOnly: { status: number; message: string } }
  | { networkError: string };

export function frame(flag: number, payload: Uint8Array): Uint8Array {
  const out = new Uint8Array(5 + payload.length);
  out[0] = flag;
  new DataView(out.buffer).setUint32(1, payload.length, false);
  out.set(payload, 5);
  return out;
}

function concat(parts: Uint8Array[]): Uint8Array {
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let at = 0;
  for (const p of parts) {
    out.set(p, at);
    at += p.length;
  }
  return out;
}

function readRequest(body: Uint8Array): Uint8Array {
  if (body[0] !== 0) throw new Error(`request frame flag ${body[0]}`);
  const n = new DataView(body.buffer, body.byteOffset).getUint32(1, false);
  if (body.length !== 5 + n) throw new Error(`request body ${body.length} bytes, frame says ${5 + n}`);
  return body.slice(5);
}

export function fakeGateway(answer: (call: FakeCall) => Answer): { fetch: typeof fetch; calls: FakeCall[] } {
  const calls: FakeCall[] = [];
  const fake = async (input: RequestInfo | URL, init?: RequestInit): Promise<Response> => {
    const headers: Record<string, string> = {};
    new Headers(init?.headers).forEach((v, k) => (headers[k] = v));
    const call = { url: String(input), headers, request: readRequest(new Uint8Array(init!.body as ArrayBuffer)) };
    calls.push(call);
    const a = answer(call);
    if ("networkError" in a) throw new TypeError(a.networkError);
    if ("trailersOnly" in a) {
      return new Response(null, {
        status: 200,
        headers: { "content-type": "application/grpc-web+proto", "grpc-status": String(a.trailersOnly.status), "grpc-message": encodeURIComponent(a.trailersOnly.message) },
      });
    }
    const trailer = new TextEncoder().encode(`grpc-status: ${a.status ?? 0}\r\ngrpc-message: ${encodeURIComponent(a.message ?? "")}\r\n`);
    const body = concat([...a.messages.map((m) => frame(0, m)), frame(0x80, trailer)]);
    return new Response(body as unknown as BodyInit, { status: 200, headers: { "content-type": "application/grpc-web+proto" } });
  };
  return { fetch: fake as typeof fetch, calls };
}
