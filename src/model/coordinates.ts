/**
 * A tree's coordinates (issue 32): where each joint's q and v start, as Pinocchio's model
 * keeps them (idx_qs, idx_vs). Joint i reads q[iq[i] … iq[i] + nq_i) and q̇, q̈, τ at
 * iv[i] … iv[i] + nv_i; nq = Σ nq_i, nv = Σ nv_i. For a robot of one-degree-of-freedom
 * joints iq[i] = iv[i] = i; a free-flyer root puts its 7 and 6 first. `ofV[k]` is the joint
 * velocity coordinate k belongs to.
 */
import type { JointModel } from './joint-model';

export interface Coordinates {
  readonly nq: number;
  readonly nv: number;
  readonly iq: Int32Array;
  readonly iv: Int32Array;
  readonly ofV: Int32Array;
}

const known = new WeakMap<readonly { joint: JointModel<unknown> }[], Coordinates>();

/** The index tables of a list of links (made once per list). */
export function coordinatesOf<T>(links: readonly { readonly joint: JointModel<T> }[]): Coordinates {
  const key = links as readonly { joint: JointModel<unknown> }[];
  const had = known.get(key);
  if (had) return had;
  const iq = new Int32Array(links.length);
  const iv = new Int32Array(links.length);
  let nq = 0;
  let nv = 0;
  const ofV: number[] = [];
  links.forEach((l, i) => {
    iq[i] = nq;
    iv[i] = nv;
    nq += l.joint.nq;
    nv += l.joint.nv;
    for (let k = 0; k < l.joint.nv; k++) ofV.push(i);
  });
  const c = { nq, nv, iq, iv, ofV: Int32Array.from(ofV) };
  known.set(key, c);
  return c;
}
