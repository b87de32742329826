// The roughness heat map: a diverging cool–warm scale (Moreland's) on the
// log of the judged roughness, white at the threshold, one decade either
// side to full blue (smooth) and full red (rough).
const STOPS = [
  [0.0, [59, 76, 192]],
  [0.25, [141, 176, 254]],
  [0.5, [236, 236, 236]],
  [0.75, [244, 154, 123]],
  [1.0, [180, 4, 38]],
];

export function heatRange(roughness) {
  const mid = Math.log10(roughness.threshold);
  return { lo: mid - 1, mid, hi: mid + 1 };
}

export function coolWarm(logValue, range) {
  const u = Math.min(1, Math.max(0, (logValue - range.lo) / (range.hi - range.lo)));
  for (let i = 1; i < STOPS.length; ++i) {
    if (u <= STOPS[i][0]) {
      const [u0, c0] = STOPS[i - 1], [u1, c1] = STOPS[i];
      const t = (u - u0) / (u1 - u0);
      return [0, 1, 2].map((k) => Math.round(c0[k] + t * (c1[k] - c0[k])));
    }
  }
  return STOPS[STOPS.length - 1][1];
}
