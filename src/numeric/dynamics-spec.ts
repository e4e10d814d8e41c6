/**
 * The DynamicsSpec of a derivation: what compiled-dynamics.ts compiles (D, the non-zero
 * ∂D_ij/∂q_k, G; G alone; D and V) as generated sources with the value vector and joint slots.
 */
import type { Poly } from '../cas/poly';
import { fillDerivedValues } from '../cas/variables';
import { massMatrixDerivatives } from '../dynamics/christoffel';
import type { Derivation } from '../dynamics/derive';
import { compilePolys, generateSource, type PolyGroups } from './compile';
import {
  buildDynamics,
  instantiate,
  triangle,
  type CompiledDynamics,
  type ClosedFormSpec,
  type DynamicsLayout,
} from './compiled-dynamics';
import {
  contractionSource,
  interpretedContraction,
  type DerivativeEntry,
} from './coriolis-contraction';
import { jointOffsets, parameterValues } from './state-values';

/**
 * The layout and the compiled groups: [0] D (upper triangle, row by row), then the
 * ∂D_ij/∂q_k of `dDEntries`, then G; [1] G alone; [2] D's upper triangle and V (for the
 * energy). D and G share their code between the groups.
 * Throws RobotConfigError naming `values.X` when a symbol has no number.
 */
function parts(d: Derivation): { layout: DynamicsLayout; groups: PolyGroups } {
  const upper: Poly[] = [];
  for (let i = 0; i < d.n; i++) for (let k = i; k < d.n; k++) upper.push(d.D[i]![k]!);
  const { entries, polys } = nonzeroDerivatives(d);
  return {
    layout: { ...stateLayout(d), dDEntries: entries },
    groups: [[...upper, ...polys, ...d.G], d.G, [...upper, d.V]],
  };
}

/** The ∂D_ij/∂q_k (i ≤ j) that are not identically zero. */
function nonzeroDerivatives(d: Derivation): {
  entries: DerivativeEntry[];
  polys: Poly[];
} {
  const dD = d.dD ?? massMatrixDerivatives(d.D, d.joints);
  const entries: DerivativeEntry[] = [];
  const polys: Poly[] = [];
  for (let k = 0; k < d.n; k++) {
    for (let i = 0; i < d.n; i++) {
      for (let j = i; j < d.n; j++) {
        const p = dD[k]![i]![j]!;
        if (p.isZero()) continue;
        entries.push([k, i, j]);
        polys.push(p);
      }
    }
  }
  return { entries, polys };
}

/** Throws RobotConfigError naming `values.X` when a symbol has no number. */
export function dynamicsSpec(d: Derivation): ClosedFormSpec {
  // its slots are the independent joints' alone (a mimic's kept sin and cos have none)
  if (d.coupled)
    throw new RangeError('coupled joints simulate on the recursion (codegen/simulation-spec.ts)');
  const { layout, groups } = parts(d);
  return {
    ...layout,
    source: generateSource(groups),
    contraction: contractionSource(d.n, layout.dDEntries, triangle(d.n)),
  };
}

/** The value vector, joint slots and offsets. */
function stateLayout(d: Derivation): Omit<DynamicsLayout, 'dDEntries'> {
  const values = parameterValues(d.robot.model);
  fillDerivedValues(values);
  return {
    n: d.n,
    values: Array.from(values, (x) => (Number.isNaN(x) ? 0 : x)),
    slots: d.joints.map((j) => ({ ...j.slots })),
    offsets: Array.from(jointOffsets(d.joints, values)),
  };
}

export function compileDynamics(
  d: Derivation,
  options: { interpret?: boolean } = {},
): CompiledDynamics {
  if (options.interpret) {
    const { layout, groups } = parts(d);
    const contraction = interpretedContraction(d.n, layout.dDEntries, triangle(d.n));
    return buildDynamics(layout, compilePolys(groups, { interpret: true }).fns, contraction, false);
  }
  return instantiate(dynamicsSpec(d));
}
