// Numbers and times as an engineer reads them.
import type { Timestamp } from "../gen/google/protobuf/timestamp";

export function count(n: number): string {
  if (n >= 1e9) return `${(n / 1e9).toFixed(2)} G`;
  if (n >= 1e6) return `${(n / 1e6).toFixed(n >= 1e7 ? 1 : 2)} M`;
  if (n >= 1e4) return `${(n / 1e3).toFixed(1)} k`;
  return n.toLocaleString("en-US");
}

export function bytes(n: number): string {
  const units = ["B", "KiB", "MiB", "GiB", "TiB"];
  let i = 0;
  let v = n;
  while (v >= 1024 && i < units.length - 1) {
    v /= 1024;
    i++;
  }
  return `${v.toFixed(i === 0 ? 0 : v >= 100 ? 0 : 1)} ${units[i]}`;
}

export function metres(v: number, digits = 3): string {
  return `${v.toFixed(digits)} m`;
}

export function millimetres(v: number): string {
  return `${(v * 1000).toFixed(1)} mm`;
}

export function time(t: Timestamp | undefined): string {
  if (!t) return "";
  const d = new Date(Number(t.seconds) * 1000 + Math.floor(t.nanos / 1e6));
  const today = new Date();
  const sameDay = d.toDateString() === today.toDateString();
  const hm = d.toLocaleTimeString("en-GB", { hour: "2-digit", minute: "2-digit", second: "2-digit" });
  return sameDay ? hm : `${d.toISOString().slice(0, 10)} ${hm}`;
}

export function duration(from: Timestamp | undefined, to: Timestamp | undefined): string {
  if (!from || !to || Number(from.seconds) === 0 || Number(to.seconds) === 0) return "";
  const s = Number(to.seconds) - Number(from.seconds) + (to.nanos - from.nanos) / 1e9;
  return s < 60 ? `${s.toFixed(1)} s` : `${Math.floor(s / 60)} min ${Math.round(s % 60)} s`;
}
