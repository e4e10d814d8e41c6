/**
 * The page's side of the worker: requests with ids, progress, and cancellation by
 * terminating and respawning the worker (a derivation is synchronous inside it, so that is
 * the only way to stop it at once). A new request supersedes the running one. Where
 * workers are unavailable, requests run in the page (the fallback), between frames.
 */
import type { Coordinates, Method } from '../dynamics/derive';
import { handleRequest } from './handler';
import type { FunctionName, ParamMode } from '../codegen/functions';
import type { FrameFunctionName } from '../codegen/frame-functions';
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import type { CodeLanguage } from '../codegen/generate';
import {
  PROTOCOL_VERSION,
  type ErrorData,
  type WorkerRequest,
  type WorkerResponse,
} from './protocol';

export type DeriveResult = Extract<WorkerResponse, { type: 'result' }>;
export type CodeResult = Extract<WorkerResponse, { type: 'code' }>;
export type IdentifyResult = Extract<WorkerResponse, { type: 'identified' }>;
export type LogResult = Extract<WorkerResponse, { type: 'log' }>;
export type StepsResult = Extract<WorkerResponse, { type: 'steps' }>;
export type CheckedResult = Extract<WorkerResponse, { type: 'checked' }>;
type Result = DeriveResult | CodeResult | IdentifyResult | LogResult | StepsResult | CheckedResult;
type Request = Extract<
  WorkerRequest,
  { type: 'derive' | 'codegen' | 'identify' | 'excite' | 'steps' | 'check' }
>;

export interface DeriveCallbacks {
  onProgress?: (stage: string, fraction: number) => void;
  /** equations to simulate, sent before the derivation ends (generic geometry) */
  onDynamics?: (spec: DynamicsSpec) => void;
}

export class DerivationError extends Error {
  override readonly name = 'DerivationError';
  constructor(
    readonly data: ErrorData,
    /** what can still be simulated (a robot too large to derive) */
    readonly dynamics?: DeriveResult['dynamics'],
  ) {
    super(data.message);
  }
}

export interface WorkerLike {
  postMessage(m: unknown): void;
  terminate(): void;
  onmessage: ((e: MessageEvent) => void) | null;
  onerror: ((e: ErrorEvent) => void) | null;
}

export type WorkerFactory = () => WorkerLike;

interface Pending {
  id: number;
  resolve: (r: Result) => void;
  reject: (e: Error) => void;
  callbacks: DeriveCallbacks;
}

export class DerivationClient {
  private worker: WorkerLike | undefined;
  private pending: Pending | undefined;
  private nextId = 1;
  private cancelledInline = new Set<number>();

  /** `factory` undefined: run in the page. */
  constructor(private readonly factory: WorkerFactory | undefined) {}

  get usesWorker(): boolean {
    return this.factory !== undefined;
  }

  derive(
    robot: unknown,
    method: Method,
    callbacks: DeriveCallbacks = {},
    coordinates: Coordinates = 'auto',
    significance: number | 'off' | 'auto' = 'auto',
  ): Promise<DeriveResult> {
    return this.send(
      { v: PROTOCOL_VERSION, id: 0, type: 'derive', robot, method, coordinates, significance },
      callbacks,
    ) as Promise<DeriveResult>;
  }

  /** The robot's equations as code (codegen/generate.ts), in the worker. */
  codegen(
    robot: unknown,
    lang: CodeLanguage,
    functions: readonly (FunctionName | FrameFunctionName)[],
    name: string,
    params: ParamMode = 'standard',
    frames?: readonly string[],
  ): Promise<CodeResult> {
    return this.send(
      {
        v: PROTOCOL_VERSION,
        id: 0,
        type: 'codegen',
        robot,
        lang,
        functions,
        name,
        params,
        ...(frames && frames.length > 0 ? { frames } : {}),
      },
      {},
    ) as Promise<CodeResult>;
  }

  /** The base parameters, and a fit to `csv` or `log` (a file, streamed) when given, in the worker. */
  identify(
    robot: unknown,
    options: {
      friction: boolean;
      csv?: string;
      log?: Blob;
      payloadLog?: Blob;
      consistent?: boolean;
    },
  ): Promise<IdentifyResult> {
    return this.send(
      { v: PROTOCOL_VERSION, id: 0, type: 'identify', robot, ...options },
      {},
    ) as Promise<IdentifyResult>;
  }

  /**
   * A synthetic log of an exciting trajectory (identification/excitation.ts), as CSV; with
   * `optimize`, of the designed one (excitation-design.ts), with its coefficients.
   */
  excite(robot: unknown, samples: number, noise: number, optimize = false): Promise<LogResult> {
    return this.send(
      { v: PROTOCOL_VERSION, id: 0, type: 'excite', robot, samples, noise, optimize },
      {},
    ) as Promise<LogResult>;
  }

  /** The derivation step by step; `link` (0-based) for one link's rows. */
  steps(robot: unknown, link?: number): Promise<StepsResult> {
    return this.send(
      {
        v: PROTOCOL_VERSION,
        id: 0,
        type: 'steps',
        robot,
        ...(link !== undefined ? { link } : {}),
      },
      {},
    ) as Promise<StepsResult>;
  }

  /** A student's answer for `entry` (D12, tau1, U21[1,4]), checked exactly. */
  check(robot: unknown, entry: string, answer: string): Promise<CheckedResult> {
    return this.send(
      { v: PROTOCOL_VERSION, id: 0, type: 'check', robot, entry, answer },
      {},
    ) as Promise<CheckedResult>;
  }

  /** Sends a request under a new id; it supersedes (cancels) the running one. */
  private send(body: Request, callbacks: DeriveCallbacks): Promise<Result> {
    this.cancel();
    const id = this.nextId++;
    const request = { ...body, id };
    return new Promise<Result>((resolve, reject) => {
      this.pending = { id, resolve, reject, callbacks };
      if (this.factory) {
        this.ensureWorker().postMessage(request);
      } else {
        // Fallback: in the page, after the current frame; cancellation is polled.
        setTimeout(() => {
          handleRequest(
            request,
            (r) => this.receive(r),
            () => this.cancelledInline.has(id),
          );
          this.cancelledInline.delete(id); // finished (or stopped): forget it
        }, 0);
      }
    });
  }

  /** Stops the running derivation at once; its promise rejects with code 'cancelled'. */
  cancel(): void {
    const p = this.pending;
    if (!p) return;
    this.pending = undefined;
    if (this.worker) {
      this.worker.terminate();
      this.worker = undefined;
    }
    this.cancelledInline.add(p.id);
    p.reject(
      new DerivationError({
        name: 'DerivationCancelled',
        code: 'cancelled',
        message: 'derivation cancelled',
      }),
    );
  }

  dispose(): void {
    this.cancel();
    this.worker?.terminate();
    this.worker = undefined;
  }

  private ensureWorker(): WorkerLike {
    if (!this.worker) {
      const w = this.factory!();
      w.onmessage = (e) => this.receive(e.data as WorkerResponse);
      w.onerror = (e) => {
        const p = this.pending;
        this.pending = undefined;
        this.worker?.terminate();
        this.worker = undefined;
        p?.reject(
          new DerivationError({
            name: 'WorkerError',
            code: 'internal',
            message: `the derivation worker stopped (${e.message || 'it may have run out of memory'}); a new one starts with the next derivation`,
          }),
        );
      };
      this.worker = w;
    }
    return this.worker;
  }

  private receive(r: WorkerResponse): void {
    const p = this.pending;
    if (!p || r.id !== p.id) return; // a superseded request's late message
    if (r.type === 'progress') p.callbacks.onProgress?.(r.stage, r.fraction);
    else if (r.type === 'dynamics') p.callbacks.onDynamics?.(r.spec);
    else if (
      r.type === 'result' ||
      r.type === 'code' ||
      r.type === 'identified' ||
      r.type === 'log' ||
      r.type === 'steps' ||
      r.type === 'checked'
    ) {
      this.pending = undefined;
      p.resolve(r);
    } else {
      this.pending = undefined;
      p.reject(new DerivationError(r.error, r.dynamics));
    }
  }
}

/** A factory of `make`'s workers; undefined where the browser has no workers. */
export function moduleWorker(make: () => Worker): WorkerFactory | undefined {
  if (typeof Worker === 'undefined') return undefined;
  return () => make() as unknown as WorkerLike;
}

/** The browser's worker, built by Vite from derive.worker.ts; undefined where unsupported. */
export function browserWorkerFactory(): WorkerFactory | undefined {
  return moduleWorker(
    () => new Worker(new URL('./derive.worker.ts', import.meta.url), { type: 'module' }),
  );
}
