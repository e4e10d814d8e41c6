/**
 * dynagen's public API: the package's one entry point (`import … from 'dynagen'`).
 *
 * The pipeline, in the order a program calls it:
 *
 *   loadRobot(document)            robot JSON (docs/robot-format.md) → RobotModel, or a
 *                                  RobotConfigError whose `errors` name each bad field
 *   derive(robot, { method, exact, coordinates })
 *                                  → Derivation: T_0i, D, Christoffel symbols, C, C q̇, G, τ
 *                                  as canonical polynomials (measured decimals as doubles,
 *                                  everything exact with `exact: true`)
 *   formatDerivation(d, format)    → 'text' | 'latex' (a standalone document) | 'json'
 *                                  (every entry as {text, latex}), as `dynagen derive` prints
 *   evaluate(d, state)             → {tau, M, G, Cqd} at one state, from the closed form
 *   newtonEuler(robot, state)      → the same from an independent numeric Newton-Euler
 *   frames(robot, names, state)    → poses, Jacobians (three references), drift, Λ, com
 *   externalTorque(robot, state, wrenches)
 *                                  → Σ J_Fᵀ w_F of wrenches at frames
 *   compileRobot(robot)            → fast numeric forward dynamics (numbers substituted)
 *   simulate(model, q0, qd0, options, duration)
 *                                  → {t, q, qd, energy} by fixed-step RK4 / symplectic Euler
 *   generateCode(robot, { lang, version })
 *                                  → C, Python, MATLAB or JavaScript files and operation counts
 *   importUrdf(text, { tip }), exportUrdf(robot)
 *                                  URDF → robot document (and notes), robot → URDF text
 *
 * A derivation works within a term budget (derive's `maxTerms`, DEFAULT_MAX_TERMS) and
 * stops with TermBudgetExceeded past it (generic twists expand beyond any size).
 *
 * Conventions: τ = D(q) q̈ + C(q, q̇) q̇ + G(q); D includes the actuator inertias; G is the
 * holding torque (G = ∂V/∂q); SI units; joint i is index i − 1 in every array.
 */
import { version } from '../package.json';
import type { Derivation } from './dynamics/derive';
import { formatReport, type OutputFormat } from './dynamics/format-report';
import { buildReport, type DerivationReport } from './dynamics/report';
import { instantiate, type CompiledDynamics } from './numeric/compiled-dynamics';
import { simulationSpec } from './codegen/simulation-spec';
import { newtonEulerDynamics, type DynamicsAtState } from './numeric/newton-euler';
import { numericRobot } from './numeric/numeric-robot';
import { evaluateDerivation } from './numeric/evaluate-derivation';
import { checkState, type JointState } from './numeric/state-values';
import { parseRobotOrThrow } from './robot/parse';
import type { RobotModel } from './robot/types';
import {
  generateCode as generateCodeOf,
  type CodegenOptions,
  type GeneratedCode,
} from './codegen/generate';
import { withBaseParameters } from './identification/base-code';
import { framesAtState, type FramesAtState } from './numeric/frames';
import { externalTorques, resolveWrenches, type ExternalWrench } from './numeric/wrenches';

export { COORDINATES, derive, METHODS } from './dynamics/derive';
export type { Coordinates, Derivation, DeriveOptions, Method } from './dynamics/derive';
export { DerivationCancelled } from './dynamics/progress';
export type { ProgressEvent, RunControl, Stage } from './dynamics/progress';
export { buildReport } from './dynamics/report';
export type { DerivationReport } from './dynamics/report';
export type { Printed } from './dynamics/present';
export { OUTPUT_FORMATS } from './dynamics/format-report';
export type { OutputFormat } from './dynamics/format-report';
export type { DynamicsAtState } from './numeric/newton-euler';
export type { JointState } from './numeric/state-values';
export type { FrameAtState, FramesAtState } from './numeric/frames';
export type { ExternalWrench } from './numeric/wrenches';
export type { JacobianReference } from './algorithms/frame-kinematics';
export { SingularInertiaError } from './numeric/compiled-dynamics';
export type { CompiledDynamics } from './numeric/compiled-dynamics';
export type { ForwardModel } from './numeric/forward-model';
export { simulate, Simulator, SimulationError } from './numeric/simulate';
export type { Integrator, SimulationOptions, TorqueMode, Trajectory } from './numeric/simulate';
export { parseRobot } from './robot/parse';
export type { ParseResult } from './robot/parse';
export { RobotConfigError } from './robot/types';
export type {
  ConfigError,
  Convention,
  InertiaFrame,
  JointType,
  LinkModel,
  Param,
  RobotModel,
} from './robot/types';
export { decodeRobot, encodeRobot, robotFragment } from './robot/url-codec';
export type { DecodeResult } from './robot/url-codec';
export { Poly } from './cas/poly';
/** The generated code of one robot (codegen/generate.ts); `params: 'base'` finds them. */
export function generateCode(model: RobotModel, options: CodegenOptions): GeneratedCode {
  return generateCodeOf(model, withBaseParameters(model, options));
}
export type { CodegenOptions, CodeLanguage, GeneratedCode } from './codegen/generate';
export { compactForm } from './codegen/compact';
export type { CompactLine } from './codegen/compact';
export { DEFAULT_FUNCTIONS, FUNCTION_NAMES } from './codegen/functions';
export type { FunctionName, ParamMode } from './codegen/functions';
export type { OpCount } from './codegen/dag';
export { importUrdf } from './urdf/urdf-import';
export type { ImportOptions, ImportResult } from './urdf/urdf-import';
export { exportUrdf } from './urdf/urdf-export';
export { UrdfError } from './urdf/urdf-model';
export { DEFAULT_MAX_TERMS, TermBudgetExceeded } from './cas/term-budget';
export { identificationLatex, identificationText, identify } from './identification/report';
export type { IdentificationReport, IdentifyOptions } from './identification/report';
export { baseValues } from './identification/base-params';
export type { BaseParam, BaseParameters } from './identification/base-params';
export { FitError, fitBaseParameters } from './identification/fit';
export type { FitResult, FittedParam, Sample } from './identification/fit';
export { formatLog, LogError, parseLog } from './identification/log-csv';

/** The package version, from package.json. */
export const VERSION: string = version;

/**
 * Validates a robot document (the parsed JSON of docs/robot-format.md). Throws a
 * RobotConfigError whose `errors` list `{path, message}` for every bad field
 * (e.g. `links[2].alpha: unknown function "foo"`).
 */
export function loadRobot(document: unknown): RobotModel {
  return parseRobotOrThrow(document);
}

/**
 * The printed derivation, as `dynagen derive --format …` prints it: `text` (one line per
 * entry), `latex` (a standalone document that pdflatex compiles) or `json` (every entry of
 * T_0i, D, the Christoffel symbols, C, G and τ as `{text, latex}`). Takes a Derivation or
 * the report `buildReport` made of it (to print one derivation in several formats).
 */
export function formatDerivation(d: Derivation | DerivationReport, format: OutputFormat): string {
  return formatReport('equations' in d ? d : buildReport(d), format);
}

/**
 * τ, M (rows), G and C q̇ at one state (q̇, q̈ default to zeros), from the derived closed
 * form. Every symbol of the robot needs a number in its `values`. Throws a RangeError for
 * a state of the wrong size.
 */
export function evaluate(d: Derivation, state: JointState): DynamicsAtState {
  checkState(d.n, state);
  return evaluateDerivation(d, state);
}

/**
 * τ, M, G and C q̇ at one state by an independent recursive Newton-Euler (the check of
 * the closed form). Every symbol of the robot needs a number in its `values`.
 */
export function newtonEuler(robot: RobotModel, state: JointState): DynamicsAtState {
  const n = robot.links.length;
  checkState(n, state);
  const zeros = new Array<number>(n).fill(0);
  return newtonEulerDynamics(
    numericRobot(robot),
    Array.from(state.q),
    state.qd ? Array.from(state.qd) : zeros,
    state.qdd ? Array.from(state.qdd) : zeros,
  );
}

/**
 * Frames at a state (issue 31): for each name (a frame of the robot's `frames`, a URDF link,
 * `link3`) its pose ⁰T_F, Jacobian in LOCAL, WORLD and LOCAL_WORLD_ALIGNED (6 × n, linear rows
 * first), drift J̇ q̇, Λ and manipulability; and the centre of mass and its Jacobian.
 */
export function frames(
  robot: RobotModel,
  names: readonly string[],
  state: JointState,
): FramesAtState {
  const n = robot.links.length;
  checkState(n, state);
  return framesAtState(
    robot,
    numericRobot(robot),
    names,
    state.q,
    state.qd ?? new Array(n).fill(0),
  );
}

/**
 * τ_ext = Σ J_Fᵀ w_F at q, the joint forces of wrenches acting at frames' origins (each in its
 * reference: local, world or local_world_aligned): τ = M q̈ + C q̇ + G − τ_ext.
 */
export function externalTorque(
  robot: RobotModel,
  state: JointState,
  wrenches: readonly ExternalWrench[],
): number[] {
  checkState(robot.links.length, state);
  return externalTorques(numericRobot(robot), resolveWrenches(robot, wrenches), state.q);
}

/**
 * The robot's derived equations with its numbers substituted, compiled to numeric
 * functions: `forward(q, qd, tau, qdd)` (q̈ = D⁻¹(τ − C q̇ − G)), `gravity`, `energy`,
 * `evaluate(q, qd, D, Cqd, G)`. Pass the result to `simulate`.
 */
export function compileRobot(robot: RobotModel): CompiledDynamics {
  return instantiate(simulationSpec(robot));
}
