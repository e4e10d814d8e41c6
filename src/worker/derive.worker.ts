/** The derivation worker: a thin shell around handleRequest. */
import { handleRequest, isRequest } from './handler';
import { PROTOCOL_VERSION } from './protocol';

const scope = self as unknown as {
  onmessage: ((e: MessageEvent) => void) | null;
  postMessage(m: unknown): void;
};

scope.onmessage = (e: MessageEvent) => {
  const msg: unknown = e.data;
  if (!isRequest(msg)) {
    scope.postMessage({
      v: PROTOCOL_VERSION,
      id: -1,
      type: 'error',
      error: { name: 'ProtocolError', code: 'protocol', message: 'malformed request' },
    });
    return;
  }
  handleRequest(msg, (r) => scope.postMessage(r));
};
