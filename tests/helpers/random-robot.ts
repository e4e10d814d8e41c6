/**
 * Random robot descriptions for property tests: random joint mixes, exact and numeric
 * and symbolic twists, full positive-definite inertia tensors, tilted gravity, both DH
 * conventions and both inertia frames, actuator inertias; each with its numbers.
 */
import { decimal, uniform } from './random';

export interface RandomRobotOptions {
  n: number;
  convention?: 'standard' | 'modified' | 'urdf';
  inertiaFrame?: 'com' | 'origin';
  /** Fraction of parameters written as symbols (with numbers in values). */
  symbolic?: number;
  /** Give every joint viscous and Coulomb friction (drawn after the rest, so the same
   * seed gives the same robot apart from its friction). */
  friction?: boolean;
  /**
   * A tree: each link's parent drawn among the base and the links before it (drawn last, so
   * the same seed gives the same links on a chain and on a tree).
   */
  tree?: boolean;
}

export function randomRobot(r: () => number, opts: RandomRobotOptions): Record<string, unknown> {
  const values: Record<string, number> = {};
  const sym = (name: string, x: number): string | number => {
    if (r() < (opts.symbolic ?? 0)) {
      values[name] = x;
      return name;
    }
    return x;
  };
  const angle = (name: string): string | number => {
    const k = r();
    if (k < 0.5) return ['0', 'pi/2', '-pi/2', 'pi', '90 deg'][Math.floor(r() * 5)]!;
    if (k < 0.75) return decimal(r, -3, 3);
    values[name] = decimal(r, -3, 3);
    return name;
  };
  const links = Array.from({ length: opts.n }, (_, i) => {
    const j = i + 1;
    const m = decimal(r, 0.5, 5);
    // A random positive-definite tensor from principal moments satisfying the triangle
    // inequality, rotated by a random rotation.
    const p = [uniform(r, 0.05, 0.3), uniform(r, 0.05, 0.3), 0];
    p[2] = uniform(r, Math.abs(p[0]! - p[1]!) + 0.01, p[0]! + p[1]! - 0.01);
    const R = randomRotation(r);
    const I = [0, 1, 2].map((a) =>
      [0, 1, 2].map((b) => R[a]!.reduce((s, _, k) => s + R[a]![k]! * p[k]! * R[b]![k]!, 0)),
    );
    const round = (x: number) => Number(x.toFixed(6));
    const com = [decimal(r, -0.3, 0.3), decimal(r, -0.3, 0.3), decimal(r, -0.3, 0.3)];
    // For inertiaFrame "origin", give the tensor about the origin (parallel-axis shift).
    const r2 = com.reduce((s, x) => s + x * x, 0);
    const shift = (a: number, b: number) =>
      opts.inertiaFrame === 'origin' ? m * ((a === b ? r2 : 0) - com[a]! * com[b]!) : 0;
    const t = (a: number, b: number) => round(I[a]![b]! + shift(a, b));
    return {
      type: r() < 0.7 ? 'R' : 'P',
      theta: r() < 0.7 ? 0 : angle(`th${j}`),
      d: sym(`d${j}`, decimal(r, -0.5, 0.5)),
      a: sym(`a${j}`, decimal(r, -0.5, 0.5)),
      alpha: angle(`al${j}`),
      mass: sym(`m${j}`, m),
      com: com.map((c, k) => sym(`r${'xyz'[k]}${j}`, c)),
      inertia: {
        xx: sym(`Ixx${j}`, t(0, 0)),
        yy: sym(`Iyy${j}`, t(1, 1)),
        zz: sym(`Izz${j}`, t(2, 2)),
        xy: sym(`Ixy${j}`, t(0, 1)),
        xz: sym(`Ixz${j}`, t(0, 2)),
        yz: sym(`Iyz${j}`, t(1, 2)),
      },
      Ia: r() < 0.5 ? 0 : sym(`Ia${j}`, decimal(r, 0, 0.5)),
    };
  });
  if (opts.convention === 'urdf') {
    // URDF joints instead of DH rows: an origin (lengths and angles as above) and an axis,
    // a coordinate axis or one of a few exact unit vectors
    const axes = [
      [0, 0, 1],
      [1, 0, 0],
      [0, -1, 0],
      [0.6, 0.8, 0],
      [0.48, -0.6, 0.64],
      [0, 0.28, -0.96],
    ];
    links.forEach((l, i) => {
      const j = i + 1;
      const rest: Record<string, unknown> = { ...l };
      for (const k of ['theta', 'd', 'a', 'alpha']) delete rest[k];
      links[i] = {
        ...rest,
        xyz: [0, 1, 2].map((k) => sym(`p${'xyz'[k]}${j}`, decimal(r, -0.4, 0.4))),
        rpy: [angle(`ro${j}`), angle(`pi${j}`), angle(`ya${j}`)],
        axis: axes[Math.floor(r() * axes.length)]!,
      } as unknown as (typeof links)[number];
    });
  }
  const gdir = [uniform(r, -1, 1), uniform(r, -1, 1), uniform(r, -1, 1)];
  const gn = Math.hypot(...gdir) || 1;
  if (opts.friction)
    links.forEach((l, i) => {
      Object.assign(l, {
        friction: {
          viscous: sym(`Fv${i + 1}`, decimal(r, 0, 2)),
          coulomb: sym(`Fc${i + 1}`, decimal(r, 0, 1)),
        },
      });
    });
  if (opts.tree)
    links.forEach((l, i) => {
      if (i > 0) Object.assign(l, { parent: Math.floor(r() * (i + 1)) });
    });
  return {
    name: 'random',
    convention: opts.convention ?? 'standard',
    inertiaFrame: opts.inertiaFrame ?? 'com',
    gravity: gdir.map((x, k) => sym(`g${'xyz'[k]}`, Number(((9.81 * x) / gn).toFixed(4)))),
    links,
    values,
  };
}

function randomRotation(r: () => number): number[][] {
  // from a random unit quaternion
  const [u1, u2, u3] = [r(), r(), r()];
  const q = [
    Math.sqrt(1 - u1) * Math.sin(2 * Math.PI * u2),
    Math.sqrt(1 - u1) * Math.cos(2 * Math.PI * u2),
    Math.sqrt(u1) * Math.sin(2 * Math.PI * u3),
    Math.sqrt(u1) * Math.cos(2 * Math.PI * u3),
  ];
  const [x, y, z, w] = q as [number, number, number, number];
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}

export function randomState(
  r: () => number,
  n: number,
): { q: number[]; qd: number[]; qdd: number[] } {
  const v = () => Array.from({ length: n }, () => uniform(r, -2, 2));
  return { q: v(), qd: v(), qdd: v() };
}
