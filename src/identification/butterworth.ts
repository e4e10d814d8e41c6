/**
 * Zero-phase low-pass filtering for measured logs (issue 23): a 4th-order Butterworth filter
 * run forward then backward (Gautier 1997's "parallel filtering" of q and τ; the filtfilt of
 * MATLAB and SciPy), so that the filtered signal has no delay and the magnitude response is
 * |H(f)|² = 1/(1 + (f/fc)⁸).
 *
 * Design by the bilinear transform with prewarping (Oppenheim & Schafer §7.1): the analog
 * prototype's poles e^{iπ(2k+n+1)/(2n)}, k = 0 … n/2 − 1, in conjugate pairs, each pair a
 * section 1/(s'² + 2 sin θ_k s' + 1) with s' = (1/K)(z − 1)/(z + 1), K = tan(π fc/fs):
 *
 *   b = K²/a₀ (1, 2, 1),   a = (1, 2(K² − 1)/a₀, (1 − qK + K²)/a₀),   a₀ = 1 + qK + K²,
 *
 * q = −2 Re(pole). Each section runs in transposed direct form II, started in its steady
 * state for the first sample (no start-up transient for a signal that starts at rest), and
 * the ends are padded by odd reflection as SciPy's filtfilt does.
 */

export interface Biquad {
  readonly b: readonly [number, number, number];
  /** a₀ = 1 */
  readonly a: readonly [number, number];
}

export const ORDER = 4;

/** The sections of a 4th-order Butterworth low-pass at cut-off fc (Hz) for sampling rate fs. */
export function butterworth(fc: number, fs: number): Biquad[] {
  if (!(fc > 0 && fc < fs / 2))
    throw new RangeError(
      `the cut-off ${fc} Hz must lie between 0 and half the sampling rate (${fs / 2} Hz)`,
    );
  const K = Math.tan((Math.PI * fc) / fs);
  return Array.from({ length: ORDER / 2 }, (_, k) => {
    const q = -2 * Math.cos((Math.PI * (2 * k + ORDER + 1)) / (2 * ORDER));
    const a0 = 1 + q * K + K * K;
    const g = (K * K) / a0;
    return { b: [g, 2 * g, g], a: [(2 * (K * K - 1)) / a0, (1 - q * K + K * K) / a0] };
  });
}

/**
 * Samples after which the filter's impulse response has fallen below `to` of its start: with
 * 10⁻¹⁴, the margin a block needs on each side for its filtered values to equal the whole
 * signal's; with 10⁻⁶, the start-up at a log's ends, where the odd reflection bends q̈.
 */
export function settlingSamples(sections: readonly Biquad[], to = 1e-14): number {
  // a section's poles have radius √a₂ (a complex pair)
  const r = Math.max(...sections.map((s) => Math.sqrt(Math.abs(s.a[1]))));
  return Math.ceil(Math.log(to) / Math.log(r)) + 8 * ORDER;
}

/** x filtered in place by the sections, forward (dir 1) or backward (dir −1), from steady state. */
function pass(sections: readonly Biquad[], x: Float64Array, dir: 1 | -1): void {
  const n = x.length;
  if (n === 0) return;
  for (const { b, a } of sections) {
    const x0 = x[dir === 1 ? 0 : n - 1]!;
    // steady state for a constant input x0 (DC gain 1): y = x0
    let z2 = (b[2] - a[1]) * x0;
    let z1 = (b[1] - a[0]) * x0 + z2;
    for (let k = dir === 1 ? 0 : n - 1; k >= 0 && k < n; k += dir) {
      const xi = x[k]!;
      const y = b[0] * xi + z1;
      z1 = b[1] * xi - a[0] * y + z2;
      z2 = b[2] * xi - a[1] * y;
      x[k] = y;
    }
  }
}

/** Forward then backward through the sections: x (already padded) filtered in place. */
export function forwardBackward(sections: readonly Biquad[], x: Float64Array): void {
  pass(sections, x, 1);
  pass(sections, x, -1);
}

/**
 * The whole signal filtered with zero phase, its ends padded by odd reflection over `pad`
 * samples (2x₀ − x_k), as filtfilt does: the reference for the blocks of log-stream.ts.
 */
export function zeroPhase(
  sections: readonly Biquad[],
  x: ArrayLike<number>,
  pad = settlingSamples(sections),
): Float64Array {
  const n = x.length;
  const p = Math.min(pad, n - 1);
  const y = new Float64Array(n + 2 * p);
  for (let k = 0; k < p; k++) y[k] = 2 * x[0]! - x[p - k]!;
  for (let k = 0; k < n; k++) y[p + k] = x[k]!;
  for (let k = 0; k < p; k++) y[p + n + k] = 2 * x[n - 1]! - x[n - 2 - k]!;
  forwardBackward(sections, y);
  return y.slice(p, p + n);
}
