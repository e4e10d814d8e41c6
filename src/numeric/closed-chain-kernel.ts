/**
 * A closed chain's generated kernels instantiated (codegen/closed-chain-spec.ts): the loops'
 * Φ and J_c for Newton's assembly (closed-chain.ts's LoopEvaluator) and the constrained
 * forward dynamics, straight-line JavaScript instead of the recursions on numbers: what the
 * simulation and the page step with.
 */
import type { RobotModel } from '../robot/types';
import { closure, LoopClosureError, type ClosedChain, type LoopEvaluator } from './closed-chain';

/** Plain data for a worker or the page: the functions' sources are numbers and indices only. */
export interface ClosedChainKernelSpec {
  /** the tree's joints */
  readonly n: number;
  /** the imposed rows (Jc's, λ's) */
  readonly rows: number;
  /** every loop's rows (phi's) */
  readonly residualRows: number;
  /** `function (q, phi, Jc)`: every row's Φ, the imposed rows' J_c (row-major) */
  readonly loops: string;
  /** `function (q, qd, tau, gains, qdd, lambda, pivots)`: constrained_fd and its LDLᵀ pivots */
  readonly dynamics: string;
  /** `function (q, G)`: the tree's G */
  readonly gravity: string;
}

/**
 * A closed chain's simulation as plain data (the page's simulation worker): the robot (its
 * loops decided again from it) and the generated kernels; `n` the actuated joints it moves,
 * `source` what tells one spec from another.
 */
export interface ClosedChainSpec {
  readonly kind: 'closed-chain';
  readonly n: number;
  readonly source: string;
  readonly model: RobotModel;
  readonly kernel: ClosedChainKernelSpec;
}

export interface ClosedChainKernel {
  readonly loops: LoopEvaluator;
  /** q̈ (every joint) and λ (imposed rows) for τ (passive joints' 0), gains [α, β] */
  dynamics(
    q: ArrayLike<number>,
    qd: ArrayLike<number>,
    tau: ArrayLike<number>,
    gains: readonly [number, number],
    qdd: Float64Array,
    lambda: Float64Array,
  ): void;
  /** the tree's G at q */
  gravity(q: ArrayLike<number>, G: Float64Array): void;
}

/** A pivot of J_c M⁻¹ J_cᵀ's LDLᵀ below this share of the largest: the pose is singular. */
const SINGULAR_PIVOT = 1e-10;

export function instantiateClosedChainKernel(
  chain: ClosedChain,
  spec: ClosedChainKernelSpec,
): ClosedChainKernel {
  // the sources are made by codegen/closed-chain-spec.ts from numbers and indices only
  // eslint-disable-next-line no-new-func
  const make = (source: string) => new Function(source)() as (...a: unknown[]) => void;
  const loopsFn = make(spec.loops);
  const dynamicsFn = make(spec.dynamics);
  const gravityFn = make(spec.gravity);
  const { n } = spec;
  const phi = new Float64Array(spec.residualRows);
  const Jc = new Float64Array(spec.rows * n);
  const pivots = new Float64Array(spec.rows);
  // each loop's first row in phi, and each imposed row's place there
  const starts: number[] = [];
  let at = 0;
  for (const l of chain.loops) {
    starts.push(at);
    at += l.type === '3D' ? 3 : 6;
  }
  const place = chain.rows.map((r) => starts[r.loop]! + r.row);
  return {
    loops: {
      at(q, jacobian) {
        loopsFn(q, phi, Jc);
        return {
          phi: place.map((k) => phi[k]!),
          J: jacobian ? chain.rows.map((_, i) => Array.from(Jc.subarray(i * n, (i + 1) * n))) : [],
        };
      },
      error(q) {
        loopsFn(q, phi, Jc);
        let position = 0;
        let angle = 0;
        chain.loops.forEach((l, k) => {
          const c = closure(l.type, phi, starts[k]!);
          position = Math.max(position, c.position);
          angle = Math.max(angle, c.angle);
        });
        return { position, angle };
      },
    },
    dynamics(q, qd, tau, gains, qdd, lambda) {
      dynamicsFn(q, qd, tau, gains, qdd, lambda, pivots);
      let top = 0;
      let low = Infinity;
      for (const d of pivots) {
        top = Math.max(top, Math.abs(d));
        low = Math.min(low, d);
      }
      if (!(low > SINGULAR_PIVOT * top))
        throw new LoopClosureError(
          `the loops are singular here (smallest pivot of Jc M⁻¹ Jcᵀ ${low.toExponential(2)}): the mechanism is at a singular pose`,
        );
    },
    gravity(q, G) {
      gravityFn(q, G);
    },
  };
}
