/** The robot in the page's URL fragment: read at start, written (debounced) on every edit. */
import { decodeRobot, fragmentValue, robotFragment, type DecodeResult } from '../robot/url-codec';

export function readLocation(hash: string): DecodeResult | undefined {
  const value = fragmentValue(hash);
  return value === undefined ? undefined : decodeRobot(value);
}

export function writeLocation(doc: unknown): string {
  const frag = robotFragment(doc);
  history.replaceState(null, '', frag);
  return location.href;
}
