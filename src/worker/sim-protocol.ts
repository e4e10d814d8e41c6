/**
 * The messages between the page and the simulation worker: plain data, tagged. Every
 * request carries a sequence number; a `state` carries the number of the last request the
 * worker had handled when it was made, so the page can tell a state made before its
 * latest request (a pause, new options) from one made after it.
 */
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import type { SimulationOptions } from '../numeric/simulate';
import type { FrameKernelSpec } from '../numeric/frame-kernel';

/** A constant wrench w = [f; m] (base axes, about the frame's origin) at a frame, by its code. */
export interface SimWrench {
  readonly spec: FrameKernelSpec;
  readonly w: readonly number[];
}

export type SimRequest =
  | { readonly seq: number; readonly type: 'load'; readonly spec: DynamicsSpec }
  | { readonly seq: number; readonly type: 'unload' }
  | {
      readonly seq: number;
      readonly type: 'start';
      readonly q0: readonly number[];
      readonly qd0: readonly number[];
      readonly options: SimulationOptions;
      readonly wrench?: SimWrench;
    }
  | {
      readonly seq: number;
      readonly type: 'options';
      readonly options: SimulationOptions;
      readonly wrench?: SimWrench;
    }
  | { readonly seq: number; readonly type: 'play'; readonly speed: number }
  | { readonly seq: number; readonly type: 'speed'; readonly speed: number }
  | { readonly seq: number; readonly type: 'pause' }
  | { readonly seq: number; readonly type: 'step' };

/** q and energy samples taken every SAMPLE_INTERVAL (sim-runner.ts) of simulated time since the last state. */
export interface SimSamples {
  readonly t: number[];
  readonly q: number[][];
  readonly energy: number[];
  /** a floating robot's momentum about its centre of mass, [l; k_G] (world axes), per sample */
  hg?: number[][];
}

export interface SimState {
  readonly seq: number;
  readonly type: 'state';
  readonly playing: boolean;
  readonly t: number;
  readonly q: number[];
  readonly samples: SimSamples;
  /** The largest relative drift of the energy from its value at the start of the run. */
  readonly maxDrift: number;
  /** Simulated seconds per wall-clock second over the last state interval (1 = real time × speed). */
  readonly realTime: number;
  /** Counters since the worker started: physics steps and the milliseconds spent in them. */
  readonly physicsSteps: number;
  readonly physicsMs: number;
  /** a robot's contacts: their forces λ now, per contact row, world axes (contact-model.ts) */
  readonly contactForces?: number[];
}

export type SimResponse =
  | { readonly seq: number; readonly type: 'loaded'; readonly generated: boolean }
  | SimState
  /** The run ended or could not start (a blow-up, a singular D, a bad initial state): `reason` is the sentence the page shows. */
  | { readonly seq: number; readonly type: 'stopped'; readonly reason: string };
