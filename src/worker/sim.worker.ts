/** The simulation worker: a thin shell around SimRunner. */
import type { SimRequest } from './sim-protocol';
import { SimRunner } from './sim-runner';

const scope = self as unknown as {
  onmessage: ((e: MessageEvent) => void) | null;
  postMessage(m: unknown): void;
};

const runner = new SimRunner({
  now: () => performance.now(),
  schedule: (f, ms) => void setTimeout(f, ms),
  post: (r) => scope.postMessage(r),
});

scope.onmessage = (e: MessageEvent) => runner.handle(e.data as SimRequest);
