/**
 * A robot held by its contacts as the simulation's model (issue 33 part 3): the free robot's
 * model (its chart, G, energy) with the forward dynamics of contact-dynamics.ts, the contacts
 * held at their frames' poses at the start (`anchors`) by Baumgarte's stabilization, α = β =
 * CONTACT_GAINS (1/s: a drift from round-off or the integrator dies in about 0.1 s). The
 * joints' stops and the implicit friction step work on the free robot's M: the command line
 * runs RK4 without stops for a robot with contacts, and says so.
 */
import type { Pose } from '../algorithms/frame-kinematics';
import {
  contactForward,
  ContactError,
  contactRowsAt,
  contactsOf,
  type Contact,
} from './contact-dynamics';
import type { CompiledDynamics, ContactSpec } from './compiled-dynamics';
import { numericRobot } from './numeric-robot';
import type { ForwardModel } from './forward-model';
import type { NumericRobot } from './numeric-robot';
import { SimulationError } from './simulate';

export const CONTACT_GAINS = 10;

export interface ContactModel extends ForwardModel {
  /** where the contacts are held: their frames' poses at the run's start */
  readonly anchors: readonly Pose<number>[];
  /** a run starts at q0: the contacts are held there */
  begin(q0: ArrayLike<number>): void;
  contactForces(q: ArrayLike<number>, v: ArrayLike<number>, tau: ArrayLike<number>): number[];
}

export function contactModel(
  free: ForwardModel,
  robot: NumericRobot,
  contacts: readonly Contact[],
  q0: ArrayLike<number>,
): ContactModel {
  const stabilization = {
    alpha: CONTACT_GAINS,
    beta: CONTACT_GAINS,
    anchors: contactRowsAt(robot, contacts, q0).poses,
  };
  const held = (q: ArrayLike<number>, v: ArrayLike<number>, tau: ArrayLike<number>) => {
    try {
      return contactForward(robot, contacts, q, v, tau, stabilization);
    } catch (e) {
      if (e instanceof ContactError) throw new SimulationError(e.message);
      throw e;
    }
  };
  return {
    n: free.n,
    ...(free.chart ? { chart: free.chart } : {}),
    ...(free.unactuated !== undefined ? { unactuated: free.unactuated } : {}),
    get anchors() {
      return stabilization.anchors;
    },
    begin(q) {
      stabilization.anchors = contactRowsAt(robot, contacts, q).poses;
    },
    contactForces: (q, v, tau) => held(q, v, tau).lambda,
    forward(q, v, tau, out) {
      out.set(held(q, v, tau).qdd);
    },
    gravity: (q, G) => free.gravity(q, G),
    evaluate: (q, v, D, Cqd, G) => free.evaluate(q, v, D, Cqd, G),
    energy: (q, v) => free.energy(q, v),
  };
}

/** A contact spec instantiated on its free robot's compiled equations (compiled-dynamics.ts). */
export function instantiateContacts(spec: ContactSpec, free: CompiledDynamics): CompiledDynamics {
  const robot = numericRobot(spec.model);
  const contacts = contactsOf(spec.model)!;
  const q0 = new Array<number>(free.chart?.nq ?? free.n).fill(0);
  if (free.chart) q0[6] = 1; // (a floating base's quaternion; begin() sets the run's own)
  return { ...contactModel(free, robot, contacts, q0), generated: free.generated };
}
