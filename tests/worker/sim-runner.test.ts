/**
 * The simulation loop behind the worker boundary: SimClient in its in-page mode and under
 * a worker shim (structured clone, asynchronous), with the real SimRunner and real timers.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { simulationSpec } from '../../src/codegen/simulation-spec';
import { simulate } from '../../src/numeric/simulate';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { parseRobotOrThrow } from '../../src/robot/parse';
import type { WorkerFactory } from '../../src/worker/client';
import { SimClient } from '../../src/worker/sim-client';
import type { SimRequest, SimResponse, SimState } from '../../src/worker/sim-protocol';
import { SimRunner } from '../../src/worker/sim-runner';

const EX = join(__dirname, '../../examples');
const spec = (f: string) =>
  simulationSpec(parseRobotOrThrow(JSON.parse(readFileSync(join(EX, f), 'utf8'))));
const OPTIONS = { dt: 1e-3, torque: 'zero', integrator: 'rk4', friction: [0, 0] } as const;
const sleep = (ms: number) => new Promise((r) => setTimeout(r, ms));

class ShimWorker {
  onmessage: ((e: MessageEvent) => void) | null = null;
  onerror: ((e: ErrorEvent) => void) | null = null;
  terminated = false;
  private readonly runner = new SimRunner({
    now: () => performance.now(),
    schedule: (f, ms) => void setTimeout(() => !this.terminated && f(), ms),
    post: (r) => {
      const copy = structuredClone(r);
      setTimeout(() => !this.terminated && this.onmessage?.({ data: copy } as MessageEvent), 0);
    },
  });
  postMessage(m: unknown): void {
    const msg = structuredClone(m) as SimRequest;
    setTimeout(() => !this.terminated && this.runner.handle(msg), 0);
  }
  terminate(): void {
    this.terminated = true;
  }
}

/** A client and everything it received. */
function setUp(factory: WorkerFactory | undefined) {
  const got: SimResponse[] = [];
  const client = new SimClient(factory, (r) => got.push(r));
  const states = () => got.filter((r): r is SimState => r.type === 'state');
  const until = async (f: () => boolean, ms = 5000) => {
    const end = Date.now() + ms;
    while (!f()) {
      if (Date.now() > end) throw new Error('timed out');
      await sleep(5);
    }
  };
  return { client, got, states, until };
}

for (const [label, factory] of [
  ['in the page', undefined],
  ['under a worker shim', () => new ShimWorker()],
] as const) {
  describe(`simulation loop (${label})`, () => {
    it('plays in real time, samples the energy, pauses and steps', async () => {
      const { client, got, states, until } = setUp(factory);
      client.send({ type: 'load', spec: spec('planar-2r.json') });
      await until(() => got.some((r) => r.type === 'loaded'));
      const start = client.send({ type: 'start', q0: [0.5, -0.3], qd0: [0, 0], options: OPTIONS });
      await until(() => states().some((s) => s.seq === start));
      const s0 = states().find((s) => s.seq === start)!;
      expect(s0).toMatchObject({ t: 0, q: [0.5, -0.3], playing: false });
      expect(s0.samples.t).toEqual([0]);
      client.send({ type: 'play', speed: 1 });
      await sleep(400);
      const pause = client.send({ type: 'pause' });
      await until(() => states().some((s) => s.seq === pause));
      const paused = states().find((s) => s.seq === pause)!;
      expect(paused.playing).toBe(false);
      // real time (the shared machine may be slow, never faster)
      expect(paused.t).toBeGreaterThan(0.15);
      expect(paused.t).toBeLessThan(0.6);
      // every state after play moved the arm forward in time; samples every 10 ms
      const played = states().filter((s) => s.playing);
      expect(played.length).toBeGreaterThan(5);
      const ts = states().flatMap((s) => s.samples.t);
      ts.slice(1).forEach((t, k) => expect(t - ts[k]!).toBeCloseTo(0.01, 9));
      // energy conserved (τ = 0, no friction, RK4)
      expect(paused.maxDrift).toBeLessThan(1e-6);
      // the same trajectory as the headless integrator
      const ref = simulate(
        instantiate(spec('planar-2r.json')),
        [0.5, -0.3],
        [0, 0],
        OPTIONS,
        paused.t,
      );
      ref.q.at(-1)!.forEach((x, i) => expect(paused.q[i]).toBeCloseTo(x, 10));
      // one step is one millisecond; nothing moves while paused
      const step = client.send({ type: 'step' });
      await until(() => states().some((s) => s.seq === step));
      expect(states().find((s) => s.seq === step)!.t).toBeCloseTo(paused.t + 1e-3, 12);
      const count = states().length;
      await sleep(100);
      expect(states().length).toBe(count);
      client.dispose();
    });

    it('a blow-up stops the run with a message; bad requests say why', async () => {
      const { client, got, until } = setUp(factory);
      client.send({ type: 'play', speed: 1 });
      await until(() => got.some((r) => r.type === 'stopped'));
      expect(got.find((r) => r.type === 'stopped')).toMatchObject({
        reason: expect.stringMatching(/^Nothing to play/),
      });
      client.send({ type: 'load', spec: spec('planar-2r.json') });
      client.send({ type: 'start', q0: [0], qd0: [0], options: OPTIONS });
      await until(() => got.filter((r) => r.type === 'stopped').length === 2);
      expect(got.filter((r) => r.type === 'stopped')[1]).toMatchObject({
        reason: expect.stringMatching(/^The simulation cannot start: initial state needs 2/),
      });
      const run = client.send({ type: 'start', q0: [0, 0], qd0: [5000, 0], options: OPTIONS });
      client.send({ type: 'play', speed: 1 });
      await until(() => got.filter((r) => r.type === 'stopped').length === 3);
      const stop = got.filter((r) => r.type === 'stopped')[2]!;
      expect(stop.seq).toBeGreaterThanOrEqual(run);
      expect(stop).toMatchObject({
        reason: expect.stringMatching(/^The simulation stopped: the simulation blew up at t = /),
      });
      client.dispose();
    });
  });
}

describe('simulation client', () => {
  it('replaces a failed worker and loads the last equations into the new one', async () => {
    const made: ShimWorker[] = [];
    const { client, got, states, until } = setUp(() => {
      const w = new ShimWorker();
      made.push(w);
      return w;
    });
    client.send({ type: 'load', spec: spec('planar-2r.json') });
    await until(() => got.some((r) => r.type === 'loaded'));
    made[0]!.onerror?.({ message: 'out of memory' } as ErrorEvent);
    expect(got.at(-1)).toMatchObject({
      type: 'stopped',
      reason: 'The simulation worker failed: out of memory',
    });
    const start = client.send({ type: 'start', q0: [0.1, 0.2], qd0: [0, 0], options: OPTIONS });
    await until(() => states().some((s) => s.seq === start));
    expect(made).toHaveLength(2);
    expect(made[0]!.terminated).toBe(true);
    client.dispose();
  });

  it('runs in the page when the browser refuses the worker', async () => {
    const { client, got, until } = setUp(() => {
      throw new Error('SecurityError');
    });
    client.send({ type: 'load', spec: spec('planar-2r.json') });
    await until(() => got.some((r) => r.type === 'loaded'));
    expect(client.usesWorker).toBe(false);
  });
});
