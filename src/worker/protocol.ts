/**
 * The messages between the page and the derivation worker: plain JSON, tagged, versioned.
 * Errors are data ({ name, code, message, path? }), never thrown across the boundary.
 */
import type { SizeAdvice } from '../cas/term-budget';
import type { Coordinates, Method } from '../dynamics/derive';
import type { Stage } from '../dynamics/progress';
import type { DerivationReport } from '../dynamics/report';
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import type { OpCount } from '../codegen/dag';
import type { FunctionName, ParamMode } from '../codegen/functions';
import type { FrameFunctionName } from '../codegen/frame-functions';
import type { CodeLanguage } from '../codegen/generate';
import type { LinkPhysics } from '../identification/consistent-fit';
import type { LogSummary } from '../identification/log-stream';
import type { FittedParam } from '../identification/fit';
import type { IdentificationReport } from '../identification/report';
import type { Payload } from '../identification/payload';
import type { JointType } from '../robot/types';
import type { StepsReport } from '../dynamics/steps-report';
import type { CheckResult } from '../dynamics/check-answer';

export const PROTOCOL_VERSION = 1;

export type WorkerRequest =
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'derive';
      readonly robot: unknown;
      readonly method: Method;
      /** `auto` when absent (dynamics/derive.ts Coordinates) */
      readonly coordinates?: Coordinates;
      /**
       * Significance filtering for display (dynamics/significance.ts): a share in (0, 1),
       * `off`, or `auto` (absent): AUTO_SIGNIFICANCE for a numeric robot whose closed form
       * has more than AUTO_SIGNIFICANCE_TERMS terms, else off.
       */
      readonly significance?: number | 'off' | 'auto';
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'codegen';
      readonly robot: unknown;
      readonly lang: CodeLanguage;
      readonly functions: readonly (FunctionName | FrameFunctionName)[];
      readonly name: string;
      /** what p holds; standard when absent */
      readonly params?: ParamMode;
      /** the frame functions' frames (absent: the tool) */
      readonly frames?: readonly string[];
    }
  | {
      /** the base parameters; with `csv` or `log` (a dropped file, read as a stream), a fit */
      readonly v: 1;
      readonly id: number;
      readonly type: 'identify';
      readonly robot: unknown;
      readonly friction: boolean;
      readonly csv?: string;
      readonly log?: Blob;
      /** with `log`: a second log, the robot holding a payload (identification/payload.ts) */
      readonly payloadLog?: Blob;
      /** also the physically consistent fit (identification/consistent-fit.ts) and its URDF */
      readonly consistent?: boolean;
    }
  | {
      /** a synthetic log (CSV) of an exciting trajectory with the robot's own numbers */
      readonly v: 1;
      readonly id: number;
      readonly type: 'excite';
      readonly robot: unknown;
      readonly samples: number;
      readonly noise: number;
      /** the designed trajectory (identification/excitation-design.ts) instead of the fixed one */
      readonly optimize?: boolean;
    }
  | {
      /** the derivation step by step (dynamics/steps-report.ts); `link` alone (0-based) */
      readonly v: 1;
      readonly id: number;
      readonly type: 'steps';
      readonly robot: unknown;
      readonly link?: number;
    }
  | {
      /** a student's answer for one entry, checked exactly (dynamics/check-answer.ts) */
      readonly v: 1;
      readonly id: number;
      readonly type: 'check';
      readonly robot: unknown;
      readonly entry: string;
      readonly answer: string;
    }
  | { readonly v: 1; readonly id: number; readonly type: 'cancel' };

export type ErrorCode =
  | 'invalid-robot'
  | 'missing-values'
  | 'too-large'
  | 'cancelled'
  | 'protocol'
  | 'internal'
  /** an answer dynagen cannot read or bring to its canonical form */
  | 'bad-answer';

export interface ErrorData {
  readonly name: string;
  readonly code: ErrorCode;
  readonly message: string;
  /** The JSON path of the offending field, e.g. `links[2].alpha`. */
  readonly path?: string;
  /** Every problem when there are several. */
  readonly errors?: readonly { path: string; message: string }[];
  /** too-large: why this robot's equations are large and what to give instead */
  readonly advice?: SizeAdvice;
}

export interface Timings {
  readonly deriveMs: number;
  readonly printMs: number;
}

export type WorkerResponse =
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'progress';
      readonly stage: Stage;
      readonly fraction: number;
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'result';
      readonly report: DerivationReport;
      readonly timings: Timings;
      /** The compiled equations for simulation, or why there are none (a symbol without a number). */
      readonly dynamics:
        | { readonly ok: true; readonly spec: DynamicsSpec }
        | { readonly ok: false; readonly error: ErrorData };
    }
  | {
      /** sent before the derivation for generic geometry: the recursion simulates at once */
      readonly v: 1;
      readonly id: number;
      readonly type: 'dynamics';
      readonly spec: DynamicsSpec;
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'code';
      readonly files: readonly { readonly name: string; readonly content: string }[];
      readonly counts: Readonly<Record<string, OpCount>>;
      /** the compact form line by line (text and LaTeX) */
      readonly lines?: readonly { readonly text: string; readonly latex: string }[];
      readonly ms: number;
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'identified';
      readonly report: IdentificationReport;
      /** the fit, when a log was sent (measured and predicted τ thinned for plotting) */
      readonly fit?: {
        readonly samples: number;
        readonly condition: number;
        /** what the numbers may mean (an ill-conditioned log) */
        readonly notes: readonly string[];
        readonly rms: readonly number[];
        readonly params: readonly FittedParam[];
        readonly measured: readonly (readonly number[])[];
        readonly predicted: readonly (readonly number[])[];
        /** each plotted sample's time in s, when the log has a t column (else plot by sample) */
        readonly time?: readonly number[];
        /** each joint's type: τ in N·m (R) or N (P) */
        readonly joints: readonly JointType[];
        /** what was read, and done to a log of q and τ only */
        readonly log: LogSummary;
        /** with `consistent`: both fits of the standard parameters, link by link */
        readonly physical?: {
          readonly leastSquares: readonly LinkPhysics[];
          readonly consistent: readonly LinkPhysics[];
          /** the robot file's own links, when it has numbers */
          readonly file?: readonly LinkPhysics[];
          readonly rms: readonly number[];
          /** the robot with the consistent fit's bodies, as a URDF */
          readonly urdf: string;
        };
        /** with `payloadLog`: the load's inertials in the last link's frame */
        readonly payload?: Payload;
      };
      readonly ms: number;
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'log';
      readonly csv: string;
      /** a designed trajectory: its coefficients (JSON text) and condition numbers */
      readonly design?: {
        readonly coefficients: string;
        readonly condition: number;
        readonly logDet: number;
        readonly fixed: { readonly condition: number; readonly logDet: number };
        /** each joint's type: q in rad (R) or m (P) */
        readonly joints: readonly JointType[];
        readonly ms: number;
      };
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'steps';
      readonly report: StepsReport;
      readonly ms: number;
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'checked';
      readonly result: CheckResult;
      readonly ms: number;
    }
  | {
      readonly v: 1;
      readonly id: number;
      readonly type: 'error';
      readonly error: ErrorData;
      /** a robot too large to derive can still be simulated (by the Newton-Euler recursion) */
      readonly dynamics?: { readonly ok: true; readonly spec: DynamicsSpec };
    };
