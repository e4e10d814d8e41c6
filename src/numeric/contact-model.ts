/**
 * A robot held by its contacts as the simulation's model (issue 33 part 3): the free robot's
 * model (its chart, G, energy) with the forward dynamics of contact-dynamics.ts, the contacts
 * held at their frames' poses at the start (`anchors`) by Baumgarte's stabilization, α = β =
 * CONTACT_GAINS (1/s: a drift from round-off or the integrator dies in about 0.1 s). The
 * joints' stops and the implicit friction step work on the free robot's M: the command line
 * runs RK4 without stops for a robot with contacts, and says so.
 */
import type { Pose } from '../algorithms/frame-kinematics';
import { contactForward, ContactError, contactRowsAt, type Contact } from './contact-dynamics';
import type { ForwardModel } from './forward-model';
import type { NumericRobot } from './numeric-robot';
import { SimulationError } from './simulate';

export const CONTACT_GAINS = 10;

export function contactModel(
  free: ForwardModel,
  robot: NumericRobot,
  contacts: readonly Contact[],
  q0: ArrayLike<number>,
): ForwardModel & { readonly anchors: readonly Pose<number>[] } {
  const anchors = contactRowsAt(robot, contacts, q0).poses;
  const stabilization = { alpha: CONTACT_GAINS, beta: CONTACT_GAINS, anchors };
  return {
    n: free.n,
    ...(free.chart ? { chart: free.chart } : {}),
    ...(free.unactuated !== undefined ? { unactuated: free.unactuated } : {}),
    anchors,
    forward(q, v, tau, out) {
      try {
        out.set(contactForward(robot, contacts, q, v, tau, stabilization).qdd);
      } catch (e) {
        if (e instanceof ContactError) throw new SimulationError(e.message);
        throw e;
      }
    },
    gravity: (q, G) => free.gravity(q, G),
    evaluate: (q, v, D, Cqd, G) => free.evaluate(q, v, D, Cqd, G),
    energy: (q, v) => free.energy(q, v),
  };
}
