/** Progress reporting and cancellation for a derivation. */
import { budgetStage } from '../cas/term-budget';
export type Stage =
  | 'transforms'
  | 'jacobians'
  | 'inertia'
  | 'christoffel'
  | 'gravity'
  | 'equations'
  | 'simplification';

/** The stages of derive(); 'simplification' (factoring for display) belongs to buildReport. */
export const STAGES: readonly Stage[] = [
  'transforms',
  'jacobians',
  'inertia',
  'christoffel',
  'gravity',
  'equations',
];
export const ALL_STAGES: readonly Stage[] = [...STAGES, 'simplification'];

export interface ProgressEvent {
  readonly stage: Stage;
  /** 0-based link (or row) being worked on within the stage, and how many there are. */
  readonly step: number;
  readonly of: number;
  /** Overall fraction done, 0…1. */
  readonly fraction: number;
}

export interface RunControl {
  onProgress?: (e: ProgressEvent) => void;
  /** Polled between steps; returning true stops the derivation with DerivationCancelled. */
  isCancelled?: () => boolean;
}

export class DerivationCancelled extends Error {
  override readonly name = 'DerivationCancelled';
  constructor() {
    super('derivation cancelled');
  }
}

/** Calls the progress hook and honours cancellation. */
export function tick(
  control: RunControl | undefined,
  stage: Stage,
  step: number,
  of: number,
): void {
  budgetStage(`${stage}, ${of > 1 ? `step ${Math.min(step + 1, of)} of ${of}` : 'start'}`);
  if (!control) return;
  if (control.isCancelled?.()) throw new DerivationCancelled();
  if (control.onProgress) {
    const s = ALL_STAGES.indexOf(stage);
    control.onProgress({
      stage,
      step,
      of,
      fraction: (s + (of > 0 ? step / of : 0)) / ALL_STAGES.length,
    });
  }
}
