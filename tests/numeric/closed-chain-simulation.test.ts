/**
 * Closed chains in simulation (issue 33 part 2, numeric/closed-chain-model.ts): along 10 s the
 * loops stay closed to 1e-9 (every row, dropped ones too), the four-bar swinging freely keeps
 * its energy, the Delta held by PD control and falling onto its hips' stops keeps its loops,
 * and a motion the loops cannot follow stops with a message instead of a wrong pose.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { closedChainOf, loopError } from '../../src/numeric/closed-chain';
import { closedChainModel } from '../../src/numeric/closed-chain-model';
import { closedChainSpec } from '../../src/codegen/closed-chain-spec';
import { instantiateClosedChainKernel } from '../../src/numeric/closed-chain-kernel';
import { rng, uniform } from '../helpers/random';
import { simulate, SimulationError, type SimulationOptions } from '../../src/numeric/simulate';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { EXAMPLES_DIR } from '../helpers/paths';

const chainOf = (f: string, edit: (d: { links: Record<string, unknown>[] }) => void = () => {}) => {
  const doc = JSON.parse(readFileSync(join(EXAMPLES_DIR, 'loops', f), 'utf8')) as {
    links: Record<string, unknown>[];
  };
  edit(doc);
  return closedChainOf(parseRobotOrThrow(doc))!;
};

/** The simulation's model: the generated kernels' (as `simulate`), or the numbers' alone. */
const modelOf = (chain: ReturnType<typeof chainOf>, generated = true) =>
  closedChainModel(
    chain,
    generated
      ? instantiateClosedChainKernel(chain, closedChainSpec(chain.model, chain.rows))
      : undefined,
  );

/** The largest closure error (m, rad) over the trajectory's poses. */
function worstClosure(
  chain: ReturnType<typeof chainOf>,
  model: ReturnType<typeof closedChainModel>,
  qs: number[][],
) {
  let worst = 0;
  for (const qa of qs) {
    const e = loopError(chain, model.treeConfiguration(qa));
    worst = Math.max(worst, e.position, e.angle);
  }
  return worst;
}

describe('closed chains in simulation', () => {
  it.each(['four-bar.json', 'palletizer.json', 'delta.json'])(
    '%s: the generated kernels give the reduced equations’ q̈ and G (1e-12)',
    (f) => {
      const chain = chainOf(f);
      const fast = modelOf(chain);
      const slow = modelOf(chain, false);
      const na = chain.active.length;
      const r = rng(3305);
      for (let k = 0; k < 8; k++) {
        const qa = Array.from({ length: na }, () => uniform(r, -0.5, 0.5));
        const qda = Array.from({ length: na }, () => uniform(r, -2, 2));
        const tau = Array.from({ length: na }, () => uniform(r, -5, 5));
        const [a, b, ga, gb] = [0, 0, 0, 0].map(() => new Float64Array(na));
        fast.forward(qa, qda, tau, a!);
        slow.forward(qa, qda, tau, b!);
        fast.gravity(qa, ga!);
        slow.gravity(qa, gb!);
        const scale = Math.max(1, ...Array.from(b!, Math.abs));
        a!.forEach((x, i) => expect(Math.abs(x - b![i]!)).toBeLessThan(1e-12 * scale));
        const gScale = Math.max(1, ...Array.from(gb!, Math.abs));
        ga!.forEach((x, i) => expect(Math.abs(x - gb![i]!)).toBeLessThan(1e-12 * gScale));
      }
    },
  );

  it('the four-bar swinging freely for 10 s: closed to 1e-9, its energy kept', () => {
    // no friction: the crank whirls and swings back under gravity
    const chain = chainOf('four-bar.json', (d) => d.links.forEach((l) => delete l.friction));
    const model = modelOf(chain);
    const options: SimulationOptions = { dt: 1e-3, torque: 'zero', integrator: 'rk4' };
    const t = simulate(model, [0], [6], options, 10, 10);
    expect(t.t.at(-1)).toBeCloseTo(10, 9);
    expect(worstClosure(chain, model, t.q)).toBeLessThan(1e-9);
    const e0 = t.energy[0]!;
    const drift = Math.max(...t.energy.map((e) => Math.abs(e - e0)));
    expect(drift).toBeLessThan(1e-6 * Math.abs(e0));
    // it did move: the crank turned through more than a turn
    expect(Math.max(...t.q.map((q) => Math.abs(q[0]!)))).toBeGreaterThan(2 * Math.PI);
  });

  it('the Delta under PD control and then falling onto its stops: closed to 1e-9 for 10 s', () => {
    const chain = chainOf('delta.json');
    const model = modelOf(chain);
    const limits = chain.active.map((j) => chain.model.links[j]!.limits);
    const pd: SimulationOptions = {
      dt: 2e-3,
      torque: 'pd',
      integrator: 'rk4',
      target: [0.4, -0.3, 0.1],
      kp: [20, 20, 20],
      kd: [1, 1, 1],
      friction: chain.active.map((j) => chain.robot.links[j]!.viscous),
      limits,
    };
    const held = simulate(model, [0, 0, 0], [1, -1, 0.5], pd, 5, 25);
    expect(worstClosure(chain, model, held.q)).toBeLessThan(1e-9);
    const end = held.q.at(-1)!;
    // (PD with gravity compensation reaches its target)
    end.forEach((q, i) => expect(q).toBeCloseTo(pd.target![i]!, 2));
    const fall = simulate(model, end, held.qd.at(-1)!, { ...pd, torque: 'zero' }, 5, 25);
    expect(worstClosure(chain, model, fall.q)).toBeLessThan(1e-9);
    // the hips rest on their stops, never past them
    for (const q of fall.q) q.forEach((x) => expect(Math.abs(x)).toBeLessThanOrEqual(1.2 + 1e-12));
    expect(fall.q.at(-1)!.every((x) => Math.abs(Math.abs(x) - 1.2) < 1e-9)).toBe(true);
  });

  it('a fall the loops cannot follow stops the simulation with a message', () => {
    const chain = chainOf('delta.json');
    const model = modelOf(chain);
    const options: SimulationOptions = { dt: 2e-3, torque: 'zero', integrator: 'rk4' };
    expect(() => simulate(model, [0, 0, 0], [0, 0, 0], options, 5)).toThrow(SimulationError);
    expect(() => simulate(model, [0, 0, 0], [0, 0, 0], options, 5)).toThrow(
      /loops cannot close|singular/,
    );
  });
});
