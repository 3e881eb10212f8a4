// Generates the TypeScript messages and gRPC-web clients of proto/asbuilt/v1
// into src/gen with Debian's protoc and @protobuf-ts/plugin (npm).
//   node scripts/generate-proto.mjs [--proto-root DIR] [--out DIR]
import { execFileSync } from "node:child_process";
import { mkdirSync, readdirSync, rmSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const app = resolve(here, "..");
const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && args[i + 1] ? resolve(args[i + 1]) : fallback;
};
const protoRoot = option("--proto-root", process.env.ASBUILT_PROTO_ROOT ?? resolve(app, "../../proto"));
const out = option("--out", join(app, "src/gen"));
const plugin = join(app, "node_modules/.bin/protoc-gen-ts");
const files = readdirSync(join(protoRoot, "asbuilt/v1"))
  .filter((f) => f.endsWith(".proto"))
  .map((f) => join(protoRoot, "asbuilt/v1", f));

rmSync(out, { recursive: true, force: true });
mkdirSync(out, { recursive: true });
execFileSync(
  "protoc",
  [
    `--plugin=protoc-gen-ts=${plugin}`,
    `--ts_out=${out}`,
    // 64-bit integers as JS numbers: sizes and counts stay far below 2^53.
    // Speed-optimised code (not optimize_code_size): a 20M-point view's
    // index of ~8500 tiles decodes several times faster.
    "--ts_opt=long_type_number,ts_nocheck",
    `--proto_path=${protoRoot}`,
    "--proto_path=/usr/include",
    ...files,
  ],
  { stdio: "inherit" },
);
console.log(`generated ${files.length} proto files into ${out}`);
