/**
 * The page's side of the simulation worker: numbers the requests, and hands every response
 * to one callback. If the worker fails it is replaced on the next request (the last
 * loaded equations are sent to the new one first). Where workers are unavailable the same
 * SimRunner runs in the page, between frames.
 */
import { moduleWorker, type WorkerFactory, type WorkerLike } from './client';
import type { SimRequest, SimResponse } from './sim-protocol';
import { SimRunner } from './sim-runner';

type Unnumbered<T> = T extends unknown ? Omit<T, 'seq'> : never;
export type SimCommand = Unnumbered<SimRequest>;

export class SimClient {
  private worker: WorkerLike | undefined;
  private inline: SimRunner | undefined;
  private lastLoad: SimRequest | undefined;
  private nextSeq = 1;
  private factory: WorkerFactory | undefined;

  /** `factory` undefined: run in the page (also when the browser refuses to start the worker). */
  constructor(
    factory: WorkerFactory | undefined,
    private readonly receive: (r: SimResponse) => void,
  ) {
    this.factory = factory;
  }

  get usesWorker(): boolean {
    return this.factory !== undefined;
  }

  /** The number of the latest request. */
  get seq(): number {
    return this.nextSeq - 1;
  }

  /** Sends a request; returns its number. */
  send(command: SimCommand): number {
    const request = { ...command, seq: this.nextSeq++ } as SimRequest;
    if (request.type === 'load') this.lastLoad = request;
    if (request.type === 'unload') this.lastLoad = undefined;
    if (this.factory && !this.worker) {
      // a new worker (or the page, if refused) gets the loaded equations first
      const replay = this.lastLoad !== request ? this.lastLoad : undefined;
      try {
        this.worker = this.spawn(this.factory);
        if (replay) this.worker.postMessage(replay);
      } catch {
        this.factory = undefined; // e.g. a Content-Security-Policy without worker-src
        if (replay) this.runInline(replay);
      }
    }
    if (this.worker) this.worker.postMessage(request);
    else this.runInline(request);
    return request.seq;
  }

  /** The fallback: the runner in the page, called asynchronously as a worker would be. */
  private runInline(request: SimRequest): void {
    this.inline ??= new SimRunner({
      now: () => performance.now(),
      schedule: (f, ms) => void setTimeout(f, ms),
      post: (r) => queueMicrotask(() => this.receive(r)),
    });
    const runner = this.inline;
    queueMicrotask(() => runner.handle(request));
  }

  dispose(): void {
    this.worker?.terminate();
    this.worker = undefined;
  }

  private spawn(factory: WorkerFactory): WorkerLike {
    const w = factory();
    w.onmessage = (e) => this.receive(e.data as SimResponse);
    w.onerror = (e) => {
      w.terminate();
      if (this.worker === w) this.worker = undefined;
      this.receive({
        seq: this.seq,
        type: 'stopped',
        reason: `The simulation worker failed: ${e.message || 'unknown error'}`,
      });
    };
    return w;
  }
}

/** The browser's worker, built by Vite from sim.worker.ts; undefined where unsupported. */
export function browserSimWorkerFactory(): WorkerFactory | undefined {
  return moduleWorker(
    () => new Worker(new URL('./sim.worker.ts', import.meta.url), { type: 'module' }),
  );
}
