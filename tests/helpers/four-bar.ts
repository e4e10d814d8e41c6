/**
 * Four-bar linkages for the closed-chain tests: a crank-rocker in any plane as a robot file,
 * and its passive angles by the cosine rule (independent of dynagen's assembly).
 */
import { uniform } from './random';

export type Doc = Record<string, unknown> & { links: Record<string, unknown>[] };

export const wrap = (x: number) => Math.atan2(Math.sin(x), Math.cos(x));

/** URDF's rpy of a rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll). */
export function rpyOf(R: number[][]): [number, number, number] {
  return [
    Math.atan2(R[2]![1]!, R[2]![2]!),
    Math.asin(-R[2]![0]!),
    Math.atan2(R[1]![0]!, R[0]![0]!),
  ];
}
export function matMul(A: number[][], B: number[][]): number[][] {
  return A.map((r) => B[0]!.map((_, j) => r.reduce((s, x, k) => s + x * B[k]![j]!, 0)));
}
export const rotZ = (t: number) => [
  [Math.cos(t), -Math.sin(t), 0],
  [Math.sin(t), Math.cos(t), 0],
  [0, 0, 1],
];
export function rpyMatrix([r, p, y]: number[]): number[][] {
  const Rx = [
    [1, 0, 0],
    [0, Math.cos(r!), -Math.sin(r!)],
    [0, Math.sin(r!), Math.cos(r!)],
  ];
  const Ry = [
    [Math.cos(p!), 0, Math.sin(p!)],
    [0, 1, 0],
    [-Math.sin(p!), 0, Math.cos(p!)],
  ];
  return matMul(rotZ(y!), matMul(Ry, Rx));
}
export const apply = (R: number[][], v: number[]) =>
  R.map((r) => r.reduce((s, x, k) => s + x * v[k]!, 0));

/**
 * A crank-rocker in the plane through the origin with axes R_plane (its z the joints' axis):
 * ground pivots A = 0 and D = d x̂, crank a (actuated, at θ0 when q = 0), coupler b, rocker c;
 * the link frames as the example's, the plane turned by R_plane.
 */
export interface FourBar {
  a: number;
  b: number;
  c: number;
  d: number;
  theta0: number;
  plane: number[][];
  masses: [number, number, number];
  gravity: number[];
}

export function fourBarGeometry(
  fb: FourBar,
  theta: number,
): { B: number[]; C: number[] } | undefined {
  const B = [fb.a * Math.cos(theta), fb.a * Math.sin(theta)];
  const dx = fb.d - B[0]!;
  const dy = -B[1]!;
  const L = Math.hypot(dx, dy);
  const x = (fb.b * fb.b - fb.c * fb.c + L * L) / (2 * L);
  const h2 = fb.b * fb.b - x * x;
  if (h2 < 0) return undefined;
  const h = Math.sqrt(h2);
  // the open branch: C to the left of B → D
  return { B, C: [B[0]! + (x * dx - h * dy) / L, B[1]! + (x * dy + h * dx) / L] };
}

export function fourBarDoc(fb: FourBar): Doc {
  const { C } = fourBarGeometry(fb, fb.theta0)!;
  const B = [fb.a * Math.cos(fb.theta0), fb.a * Math.sin(fb.theta0)];
  const phi0 = Math.atan2(C[1]! - B[1]!, C[0]! - B[0]!);
  const psi0 = Math.atan2(C[1]!, C[0]! - fb.d);
  const rod = (m: number, l: number) => ({
    xx: m * 1e-4,
    yy: (m * l * l) / 12,
    zz: (m * l * l) / 12,
  });
  const [m1, m2, m3] = fb.masses;
  return {
    name: 'four-bar',
    convention: 'urdf',
    gravity: fb.gravity,
    links: [
      {
        name: 'crank',
        type: 'R',
        xyz: [0, 0, 0],
        rpy: rpyOf(matMul(fb.plane, rotZ(fb.theta0))),
        mass: m1,
        com: [fb.a / 2, 0, 0],
        inertia: rod(m1, fb.a),
      },
      {
        name: 'coupler',
        type: 'R',
        xyz: [fb.a, 0, 0],
        rpy: [0, 0, phi0 - fb.theta0],
        mass: m2,
        com: [fb.b / 2, 0, 0],
        inertia: rod(m2, fb.b),
        actuated: false,
      },
      {
        name: 'rocker',
        type: 'R',
        parent: 0,
        xyz: apply(fb.plane, [fb.d, 0, 0]),
        rpy: rpyOf(matMul(fb.plane, rotZ(psi0))),
        mass: m3,
        com: [fb.c / 2, 0, 0],
        inertia: rod(m3, fb.c),
        actuated: false,
      },
    ],
    frames: [
      { name: 'coupler_tip', link: 'coupler', xyz: [fb.b, 0, 0] },
      { name: 'rocker_tip', link: 'rocker', xyz: [fb.c, 0, 0] },
    ],
    loops: [{ name: 'c', frames: ['coupler_tip', 'rocker_tip'], type: '3D' }],
  };
}

/** The passive angles by the cosine rule at the crank's q1. */
export function analyticPassive(fb: FourBar, q1: number): [number, number] | undefined {
  const g0 = fourBarGeometry(fb, fb.theta0)!;
  const B0 = [fb.a * Math.cos(fb.theta0), fb.a * Math.sin(fb.theta0)];
  const phi0 = Math.atan2(g0.C[1]! - B0[1]!, g0.C[0]! - B0[0]!);
  const psi0 = Math.atan2(g0.C[1]!, g0.C[0]! - fb.d);
  const g = fourBarGeometry(fb, fb.theta0 + q1);
  if (!g) return undefined;
  const phi = Math.atan2(g.C[1]! - g.B[1]!, g.C[0]! - g.B[0]!);
  const psi = Math.atan2(g.C[1]!, g.C[0]! - fb.d);
  return [wrap(phi - phi0 - q1), wrap(psi - psi0)];
}

/** The example's four-bar, as its file gives it. */
export const EXAMPLE: FourBar = {
  a: 0.1,
  b: 0.35,
  c: 0.3,
  d: 0.4,
  theta0: Math.PI / 2,
  plane: rotZ(0),
  masses: [0.4, 0.8, 0.7],
  gravity: [0, -9.81, 0],
};

/** A random Grashof crank-rocker (the crank the shortest link) in a random plane. */
export function randomFourBar(r: () => number): FourBar {
  for (;;) {
    const [a, b, c, d] = [
      uniform(r, 0.05, 0.2),
      uniform(r, 0.2, 0.8),
      uniform(r, 0.2, 0.8),
      uniform(r, 0.2, 0.8),
    ];
    const l = Math.max(b, c, d);
    if (a + l < b + c + d - l - 0.02 && a < 0.8 * Math.min(b, c, d))
      return {
        a,
        b,
        c,
        d,
        theta0: uniform(r, -Math.PI, Math.PI),
        // 60° twists and the like: the plane turned by arbitrary roll, pitch, yaw
        plane: rpyMatrix([
          uniform(r, -Math.PI, Math.PI),
          uniform(r, -1.4, 1.4),
          uniform(r, -Math.PI, Math.PI),
        ]),
        masses: [uniform(r, 0.1, 2), uniform(r, 0.1, 2), uniform(r, 0.1, 2)],
        gravity: [uniform(r, -10, 10), uniform(r, -10, 10), uniform(r, -10, 10)],
      };
  }
}
