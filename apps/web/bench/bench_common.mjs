// What the web benchmarks (run.mjs, sequence.mjs) share: running a tool, and the median and range
// of a set of timings, formatted as their tables print them.
import { execFileSync } from 'node:child_process';

export const run = (file, argv, env = {}) =>
  execFileSync(file, argv, { encoding: 'utf8', maxBuffer: 1 << 26, env: { ...process.env, ...env } });
export const stat = (xs) => {
  const s = [...xs].sort((a, b) => a - b), m = s.length >> 1;
  return { median: s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2, min: s[0], max: s.at(-1) };
};
export const fmt = (x, digits = 1) =>
  Number.isFinite(x) ? x.toLocaleString('en-US', { minimumFractionDigits: digits, maximumFractionDigits: digits }) : '–';
export const fmtStat = (s, digits = 1) => `${fmt(s.median, digits)} (${fmt(s.min, digits)}–${fmt(s.max, digits)})`;
