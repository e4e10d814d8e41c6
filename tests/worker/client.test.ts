/**
 * The worker protocol under a worker shim: the real handler, run asynchronously behind
 * postMessage / onmessage / terminate, as the browser's Worker would.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { derive } from '../../src/dynamics/derive';
import { instantiate } from '../../src/numeric/compiled-dynamics';
import { evaluateDerivation } from '../../src/numeric/evaluate-derivation';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { DerivationClient, DerivationError, type WorkerFactory } from '../../src/worker/client';
import { handleRequest, isRequest } from '../../src/worker/handler';
import type { WorkerResponse } from '../../src/worker/protocol';

const EX = join(__dirname, '../../examples');
const load = (f: string) =>
  JSON.parse(readFileSync(join(EX, f), 'utf8')) as Record<string, unknown>;

class ShimWorker {
  onmessage: ((e: MessageEvent) => void) | null = null;
  onerror: ((e: ErrorEvent) => void) | null = null;
  terminated = false;
  static made: ShimWorker[] = [];
  constructor() {
    ShimWorker.made.push(this);
  }
  postMessage(m: unknown): void {
    // structured clone at the boundary, and asynchronous, like a real worker
    const msg = structuredClone(m);
    setTimeout(() => {
      if (this.terminated || !isRequest(msg)) return;
      handleRequest(msg, (r: WorkerResponse) => {
        const copy = structuredClone(r);
        setTimeout(() => !this.terminated && this.onmessage?.({ data: copy } as MessageEvent), 0);
      });
    }, 0);
  }
  terminate(): void {
    this.terminated = true;
  }
}

const factory: WorkerFactory = () => new ShimWorker();

describe('worker protocol', () => {
  it('returns the report, progress and compiled dynamics as plain data', async () => {
    const client = new DerivationClient(factory);
    const stages: string[] = [];
    const r = await client.derive(load('stanford-1988.json'), 'energy', {
      onProgress: (s) => stages.push(s),
    });
    expect(r.type).toBe('result');
    expect(r.report.n).toBe(3);
    expect(r.report.equations[2]!.text).toContain('(Ia3 + M3)*qdd3');
    expect(new Set(stages)).toEqual(
      new Set([
        'transforms',
        'jacobians',
        'inertia',
        'christoffel',
        'gravity',
        'equations',
        'simplification',
      ]),
    );
    expect(r.dynamics.ok).toBe(true);
    if (!r.dynamics.ok) return;
    // the spec, rebuilt on the page side, computes what the derivation says
    const model = parseRobotOrThrow(load('stanford-1988.json'));
    const d = derive(model);
    const cd = instantiate(r.dynamics.spec);
    const s = { q: [0.3, -0.7, 0.4], qd: [0.5, 0.2, -0.1], qdd: [0, 0, 0] };
    const M = new Float64Array(9);
    const C = new Float64Array(3);
    const G = new Float64Array(3);
    cd.evaluate(s.q, s.qd, M, C, G);
    const ref = evaluateDerivation(d, s);
    ref.G.forEach((g, i) => expect(G[i]).toBeCloseTo(g, 12));
    ref.Cqd.forEach((c, i) => expect(C[i]).toBeCloseTo(c, 12));
    client.dispose();
  });

  it('reports errors as data with the field path', async () => {
    const client = new DerivationClient(factory);
    const bad = { links: [{ type: 'R', mass: 'm', alpha: 'foo(2)' }] };
    const e = await client.derive(bad, 'energy').catch((x: unknown) => x);
    expect(e).toBeInstanceOf(DerivationError);
    const data = (e as DerivationError).data;
    expect(data.code).toBe('invalid-robot');
    expect(data.path).toBe('links[0].alpha');
    expect(data.message).toMatch(/unknown function "foo"/);
    const exp = await client
      .derive({ links: [{ type: 'R', mass: 'm^0.5' }] }, 'energy')
      .catch((x: unknown) => x);
    expect((exp as DerivationError).data.path).toBe('links[0].mass');
    client.dispose();
  });

  it('says why there is nothing to simulate when a symbol has no number', async () => {
    const client = new DerivationClient(factory);
    const r = await client.derive({ links: [{ type: 'R', mass: 'm', a: 1 }] }, 'energy');
    expect(r.dynamics.ok).toBe(false);
    if (!r.dynamics.ok)
      expect(r.dynamics.error.message).toMatch(/values\.m: no number for symbol "m"/);
    client.dispose();
  });

  it('cancels by terminating the worker, and a new request supersedes the running one', async () => {
    ShimWorker.made = [];
    const client = new DerivationClient(factory);
    const first = client.derive(load('puma560-symbolic.json'), 'energy').catch((x: unknown) => x);
    const second = client.derive(load('planar-2r.json'), 'energy');
    const e = await first;
    expect((e as DerivationError).data.code).toBe('cancelled');
    expect(ShimWorker.made[0]!.terminated).toBe(true);
    expect((await second).report.n).toBe(2);
    const third = client.derive(load('panda7-symbolic.json'), 'energy').catch((x: unknown) => x);
    client.cancel();
    expect(((await third) as DerivationError).data.code).toBe('cancelled');
    expect(ShimWorker.made.length).toBe(2);
    expect(ShimWorker.made[1]!.terminated).toBe(true);
    client.dispose();
  });

  it('falls back to running in the page without workers', async () => {
    const client = new DerivationClient(undefined);
    expect(client.usesWorker).toBe(false);
    const r = await client.derive(load('planar-3r.json'), 'lagrange-euler');
    expect(r.report.method).toBe('lagrange-euler');
    const p = client.derive(load('puma560-symbolic.json'), 'energy').catch((x: unknown) => x);
    client.cancel();
    expect(((await p) as DerivationError).data.code).toBe('cancelled');
  });

  it('rejects malformed requests', () => {
    expect(isRequest({ v: 2, id: 1, type: 'derive' })).toBe(false);
    expect(isRequest({ v: 1, id: 'x', type: 'derive' })).toBe(false);
    expect(isRequest(null)).toBe(false);
    expect(isRequest({ v: 1, id: 1, type: 'derive', robot: {}, method: 'energy' })).toBe(true);
  });
});
