/// <reference types="vitest/config" />
import { defineConfig } from "vite";

// `npm run dev` proxies the API to a local asbuiltd (its HTTP gateway).
const gateway = process.env.ASBUILT_GATEWAY ?? "http://127.0.0.1:8080";

export default defineConfig({
  base: "./",
  build: { outDir: process.env.ASBUILT_WEB_OUT ?? "dist", emptyOutDir: true, chunkSizeWarningLimit: 1200, target: "es2022" },
  server: { proxy: { "/asbuilt.v1.": gateway, "/v1": gateway, "/healthz": gateway } },
  test: { include: ["src/**/*.test.ts"], environment: "node" },
});
