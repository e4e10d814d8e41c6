/**
 * Logs as robots record them (issue 23 part 2): the zero-phase Butterworth filter's response,
 * the streamed blocks against the whole signal's filtfilt, central differences, decimation,
 * the messages for gaps, unequal steps and NaN rows, and the loop a lab runs: a 1 kHz log of
 * q (a 2¹⁸-count encoder) and τ (1% noise) simulated from the generated dynamics, fitted,
 * predicting τ on a second, unseen trajectory within 2% RMS of each joint's range.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { baseParameters } from '../../src/identification/base-params';
import { butterworth, settlingSamples, zeroPhase } from '../../src/identification/butterworth';
import { excitationLog } from '../../src/identification/excitation';
import { fitBaseParameters } from '../../src/identification/fit';
import { LogReader, readLog } from '../../src/identification/log-stream';
import { numericRegressor } from '../../src/identification/numeric-regressor';
import { identificationModel } from '../../src/identification/standard-params';
import { numericRobot } from '../../src/numeric/numeric-robot';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { relativeError } from '../helpers/compare';
import { rng } from '../helpers/random';

const EX = join(__dirname, '..', '..', 'examples');

/** Amplitude of a filtered sinusoid of f Hz over the middle 2 s of 4 s at fs (by its RMS). */
function gainAt(f: number, fc: number, fs: number): number {
  const x = Array.from({ length: 4 * fs }, (_, k) => Math.sin((2 * Math.PI * f * k) / fs));
  const y = zeroPhase(butterworth(fc, fs), x);
  let power = 0;
  for (let k = fs; k < 3 * fs; k++) power += y[k]! ** 2;
  return Math.sqrt((2 * power) / (2 * fs));
}

describe('the zero-phase Butterworth filter', () => {
  it('passes what lies well below the cut-off, halves the power at it, stops what lies above', () => {
    // forward-backward: |H|² = 1 / (1 + (f/fc)⁸)
    for (const [f, want] of [
      [1, 1 / (1 + (1 / 20) ** 8)],
      [20, 0.5],
      [100, 1 / (1 + 5 ** 8)],
    ] as const)
      expect(Math.abs(gainAt(f, 20, 1000) - want)).toBeLessThan(1e-3 * Math.max(want, 1e-3));
  });
  it('adds no delay: a slow sinusoid comes out in phase', () => {
    const fs = 1000;
    const x = Array.from({ length: 4000 }, (_, k) => Math.sin((2 * Math.PI * 0.5 * k) / fs));
    const y = zeroPhase(butterworth(20, fs), x);
    expect(relativeError(Array.from(y.slice(500, 3500)), x.slice(500, 3500))).toBeLessThan(1e-6);
  });
  it('refuses a cut-off beyond half the sampling rate, naming it', () => {
    expect(() => butterworth(600, 1000)).toThrow(/cut-off 600 Hz must lie between 0 and half/);
  });
});

/** A log of t, q1, q2, tau1, tau2 from two random walks (several blocks long). */
function walkLog(rows: number, dt: number) {
  const r = rng(5);
  const q = [0, 0];
  const tau = [0, 0];
  const lines = ['t,q1,q2,tau1,tau2'];
  const series: number[][] = [[], [], [], []];
  for (let k = 0; k < rows; k++) {
    for (let i = 0; i < 2; i++) {
      q[i]! += 1e-3 * (2 * r() - 1);
      tau[i]! += 1e-2 * (2 * r() - 1);
    }
    const row = [...q, ...tau];
    row.forEach((x, c) => series[c]!.push(x));
    lines.push([k * dt, ...row].join(','));
  }
  return { text: lines.join('\n') + '\n', series };
}

describe('a log of t, q and τ only', () => {
  it('streamed in blocks, it is the whole signal filtered, differentiated and decimated', () => {
    const dt = 1e-3;
    const { text, series } = walkLog(30_000, dt);
    const { samples, summary } = readLog(text, 2, { decimate: 1 });
    const sections = butterworth(20, 1000);
    // the filter's start-up at each end is dropped
    const trim = settlingSamples(sections, 1e-6);
    expect(summary).toEqual({
      rows: 30_000,
      kept: 30_000 - 2 * trim,
      processed: { rate: 1 / dt, cutoff: 20, decimate: 1 },
    });
    const whole = series.map((s) => zeroPhase(sections, s, settlingSamples(sections) + 1));
    for (const k of [trim, 8191, 8192, 8193, 20_000, 29_999 - trim]) {
      const s = samples[k - trim]!;
      for (let i = 0; i < 2; i++) {
        const f = whole[i]!;
        expect(Math.abs(s.q[i]! - f[k]!)).toBeLessThan(1e-12);
        expect(Math.abs(s.tau[i]! - whole[2 + i]![k]!)).toBeLessThan(1e-12);
        expect(Math.abs(s.qd[i]! - (f[k + 1]! - f[k - 1]!) / (2 * dt))).toBeLessThan(1e-8);
        expect(Math.abs(s.qdd[i]! - (f[k + 1]! - 2 * f[k]! + f[k - 1]!) / (dt * dt))).toBeLessThan(
          1e-4,
        );
      }
    }
    // by default every fs / (4 fc) = 12th sample is kept
    expect(readLog(text, 2).samples.length).toBe(Math.floor((29_999 - 2 * trim) / 12) + 1);
  });

  it('line by line, it holds a block and its margins, not the log', () => {
    const r = new LogReader(1);
    r.line('t,q1,tau1', 1);
    for (let k = 0; k < 200_000; k++) r.line(`${k * 1e-3},${Math.sin(k * 1e-3)},1`, k + 2);
    const held = (r as unknown as { raw: unknown[] }).raw.length;
    expect(held).toBeLessThan(8192 + 2 * 2000);
    const trim = settlingSamples(butterworth(20, 1000), 1e-6);
    expect(r.finish().summary.kept).toBe(Math.floor((199_999 - 2 * trim) / 12) + 1);
  });

  it.each([
    [
      't,q1,tau1\n0,0,0\n0.001,0,0\n0.003,0,0\n',
      /line 4, column "t": a step of 0.002 s where the log's is 0.001 s \(a gap/,
    ],
    ['t,q1,tau1\n0,0,0\n0.001,0,0\n0.0015,0,0\n', /line 4, column "t": a step of 0.0005 s/],
    ['t,q1,tau1\n0,0,0\n0.001,NaN,0\n', /line 3, column "q1": not a number \("NaN"\)/],
    ['t,q1,tau1\n0,0,0\n0.001,0,\n', /line 3, column "tau1": not a number \(""\)/],
    ['t,q1,tau1\n0,0,0\n0,0,0\n', /line 3, column "t": the time must increase/],
    ['q1,tau1\n0,0\n', /no column "t" .*needs its time column t/],
    [
      't,q1,tau1\n0,0,0\n0.001,0,0\n',
      /needs more than 642 samples \(2 given\).*0\.32 s at each end/,
    ],
  ])('refuses %j, naming the row', (text, message) => {
    expect(() => readLog(text, 1)).toThrow(message);
  });

  it('a cut-off beyond half the sampling rate is refused with the rate', () => {
    expect(() => readLog('t,q1,tau1\n0,0,0\n0.01,0,0\n0.02,0,0\n', 1, { cutoff: 80 })).toThrow(
      /line 3: the cut-off 80 Hz must lie between 0 and half the sampling rate \(50 Hz\).*samples at 100 Hz/,
    );
  });
});

describe('the loop a lab runs', () => {
  it('a 1 kHz log of encoder counts and noisy τ, fitted, predicts τ on an unseen trajectory within 2% of each joint’s range', () => {
    const model = parseRobotOrThrow(JSON.parse(readFileSync(join(EX, 'puma560.json'), 'utf8')));
    const nr = numericRobot(model);
    const n = nr.links.length;
    const b = baseParameters(identificationModel(model));
    // 30 s at 1 kHz: positions from a 2¹⁸-count encoder, τ from the generated recursion
    // (numeric-kernels.ts, through excitationLog) with 1% noise of each joint's RMS
    const truth = excitationLog(nr, { samples: 30_000, dt: 1e-3, noise: 0, seed: 3 });
    const count = (2 * Math.PI) / 2 ** 18;
    const rms = Array.from({ length: n }, (_, i) =>
      Math.sqrt(truth.reduce((s, row) => s + row.tau[i]! ** 2, 0) / truth.length),
    );
    const r = rng(9);
    const gauss = () => Math.sqrt(-2 * Math.log(1 - r())) * Math.cos(2 * Math.PI * r());
    const lines = [
      [
        't',
        ...Array.from({ length: n }, (_, i) => `q${i + 1}`),
        ...Array.from({ length: n }, (_, i) => `tau${i + 1}`),
      ].join(','),
      ...truth.map((row) =>
        [
          row.t.toFixed(3),
          ...row.q.map((x) => Math.round(x / count) * count),
          ...row.tau.map((x, i) => x + 0.01 * rms[i]! * gauss()),
        ].join(','),
      ),
    ];
    const { samples, summary } = readLog(lines.join('\n'), n);
    expect(summary.processed!.rate).toBeCloseTo(1000, 6);
    const fit = fitBaseParameters(b, samples);
    // an unseen trajectory, exact
    const unseen = excitationLog(nr, { samples: 2000, dt: 0.005, noise: 0, seed: 11 });
    const reg = numericRegressor(b.idm);
    const Y = new Float64Array(n * reg.P);
    const predicted = unseen.map((s) => {
      reg.evaluate(s.q, s.qd, s.qdd, Y);
      return Array.from({ length: n }, (_, i) =>
        b.base.reduce((t, p, k) => t + Y[i * reg.P + p.column]! * fit.params[k]!.value, 0),
      );
    });
    for (let i = 0; i < n; i++) {
      const tau = unseen.map((s) => s.tau[i]!);
      const range = Math.max(...tau) - Math.min(...tau);
      const err = Math.sqrt(
        unseen.reduce((s, row, k) => s + (predicted[k]![i]! - row.tau[i]!) ** 2, 0) / unseen.length,
      );
      expect(err / range, `joint ${i + 1}`).toBeLessThan(0.02);
    }
  });
});
