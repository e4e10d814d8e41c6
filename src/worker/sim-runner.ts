/**
 * The simulation loop, apart from the page: it instantiates the compiled equations, runs
 * the fixed-step integrator in real time (times the speed) in short ticks, and posts the
 * state after each tick with the energy samples taken since the last one. The page only
 * draws the latest state, so the physics never delays a frame. Used unchanged by the
 * simulation worker and, where workers are unavailable, in the page.
 *
 * When the integration cannot keep up (the JIT has not yet optimized a large arm's code,
 * or a slow machine) it runs slower than real time rather than piling up work; the state
 * says how fast it ran.
 */
import {
  instantiate,
  SingularInertiaError,
  type CompiledDynamics,
} from '../numeric/compiled-dynamics';
import { SimulationError, Simulator, type SimulationOptions } from '../numeric/simulate';
import { instantiateFrameKernel, wrenchTorque } from '../numeric/frame-kernel';
import type { SimRequest, SimResponse, SimSamples, SimWrench } from './sim-protocol';

export interface RunnerHost {
  now(): number;
  schedule(f: () => void, ms: number): void;
  post(r: SimResponse): void;
}

/** Simulated seconds between energy and q samples (the plots' resolution). */
const SAMPLE_INTERVAL = 0.01;
/** Wall-clock milliseconds between ticks while playing. */
const TICK_MS = 8;
/** A tick stops stepping after this long, so requests never wait for long. */
const TICK_BUDGET_MS = 12;
/** Behind real time by more than this (s): carry on from here, slower, instead of catching up. */
const MAX_LAG = 0.1;
/**
 * After a load, the compiled code is run in slices (every other WARM_SLICE_MS, so as to
 * leave the machine to a new derivation and the page's typesetting) until the JIT has
 * made it fast enough for real time with room to spare, or for at most WARM_UP_MS. A
 * 7-joint arm's code starts ~60 times slower than when optimized (npm run bench).
 */
const WARM_UP_MS = 4000;
const WARM_SLICE_MS = 10;
/** Warming starts this long after a load (the page is showing the new equations then), with a short first slice (small arms' code is fast at once). */
const WARM_DELAY_MS = 250;
const WARM_FIRST_SLICE_MS = 2;
/** Forward-dynamics evaluations per second at which warming stops: RK4 at 1 kHz in a quarter of a core. */
const WARM_ENOUGH = 16_000;

export class SimRunner {
  private dynamics: CompiledDynamics | undefined;
  private sim: Simulator | undefined;
  private seq = 0;
  private playing = false;
  private speed = 1;
  private anchorWall = 0;
  private anchorT = 0;
  private ticking = false;
  private samples: SimSamples = { t: [], q: [], energy: [] };
  private nextSample = 0;
  private energy0 = 0;
  private maxDrift = 0;
  private physicsSteps = 0;
  private physicsMs = 0;
  private lastPostWall = 0;
  private lastPostT = 0;
  /** a floating robot's momentum, written by the compiled code */
  private readonly h = new Float64Array(6);

  constructor(private readonly host: RunnerHost) {}

  handle(r: SimRequest): void {
    this.seq = r.seq;
    switch (r.type) {
      case 'load':
        this.endRun();
        try {
          this.dynamics = instantiate(r.spec);
        } catch (e) {
          this.dynamics = undefined;
          this.stop(`The compiled equations could not be loaded: ${(e as Error).message}`);
          return;
        }
        this.host.post({ seq: r.seq, type: 'loaded', generated: this.dynamics.generated });
        this.warmUp(this.dynamics);
        return;
      case 'unload':
        this.endRun();
        this.dynamics = undefined;
        return;
      case 'start':
        this.start(r);
        return;
      case 'options':
        if (this.sim) this.sim.options = withWrench(r.options, r.wrench);
        return;
      case 'play':
        if (!this.sim) {
          this.stop('Nothing to play: the simulation has not started.');
          return;
        }
        this.speed = r.speed;
        this.playing = true;
        this.anchor();
        if (!this.ticking) {
          this.ticking = true;
          this.host.schedule(() => this.tick(), 0);
        }
        return;
      case 'speed':
        this.speed = r.speed;
        this.anchor();
        return;
      case 'pause':
        this.playing = false;
        if (this.sim) this.postState();
        return;
      case 'step':
        this.playing = false;
        if (!this.sim) {
          this.stop('Nothing to step: the simulation has not started.');
          return;
        }
        if (this.advance(1, Infinity)) this.postState();
        return;
    }
  }

  private start(r: Extract<SimRequest, { type: 'start' }>): void {
    this.endRun();
    if (!this.dynamics) {
      this.stop('Nothing to simulate: the equations have not been compiled.');
      return;
    }
    try {
      // (contacts are held where they are at the start: numeric/contact-model.ts)
      this.dynamics.begin?.(r.q0);
      this.sim = new Simulator(this.dynamics, r.q0, r.qd0, withWrench(r.options, r.wrench));
      this.energy0 = this.sim.energy();
    } catch (e) {
      this.sim = undefined;
      this.stop(`The simulation cannot start: ${(e as Error).message}`);
      return;
    }
    this.maxDrift = 0;
    this.nextSample = 0;
    this.sample();
    this.postState();
  }

  private endRun(): void {
    this.sim = undefined;
    this.playing = false;
    this.samples = { t: [], q: [], energy: [] };
  }

  private stop(reason: string): void {
    this.endRun();
    this.host.post({ seq: this.seq, type: 'stopped', reason });
  }

  /** Real time starts counting again from the current state. */
  private anchor(): void {
    this.anchorWall = this.host.now();
    this.anchorT = this.sim?.t ?? 0;
    this.lastPostWall = this.anchorWall;
    this.lastPostT = this.anchorT;
  }

  private tick(): void {
    const sim = this.sim;
    if (!this.playing || !sim) {
      this.ticking = false;
      return;
    }
    const now = this.host.now();
    let target = this.anchorT + ((now - this.anchorWall) / 1000) * this.speed;
    if (target - sim.t > MAX_LAG) {
      // too slow for real time: go on from here rather than try to catch up
      this.anchorWall = now;
      this.anchorT = sim.t;
      target = sim.t + (TICK_MS / 1000) * this.speed;
    }
    const steps = Math.floor((target - sim.t) / sim.options.dt + 1e-9);
    if (steps > 0 && !this.advance(steps, now + TICK_BUDGET_MS)) {
      this.ticking = false;
      return;
    }
    this.postState();
    this.host.schedule(() => this.tick(), TICK_MS);
  }

  /** Up to `steps` steps, until `deadline`; false (and a `stopped` message) if the run failed. */
  private advance(steps: number, deadline: number): boolean {
    const sim = this.sim!;
    const t0 = this.host.now();
    try {
      for (let k = 0; k < steps; k++) {
        sim.step();
        this.physicsSteps++;
        this.sample();
        if ((k & 3) === 3 && this.host.now() > deadline) break;
      }
    } catch (e) {
      const why =
        e instanceof SimulationError || e instanceof SingularInertiaError
          ? e.message
          : `unexpected error: ${(e as Error).message}`;
      this.stop(`The simulation stopped: ${why}`);
      return false;
    } finally {
      this.physicsMs += this.host.now() - t0;
    }
    return true;
  }

  private sample(): void {
    const sim = this.sim!;
    if (sim.t + 1e-12 < this.nextSample) return;
    this.nextSample = sim.t + SAMPLE_INTERVAL;
    const e = sim.energy();
    this.samples.t.push(sim.t);
    this.samples.q.push(Array.from(sim.q));
    this.samples.energy.push(e);
    const d = this.dynamics;
    if (d?.momentum) {
      d.momentum(sim.q, sim.qd, this.h);
      (this.samples.hg ??= []).push(Array.from(this.h));
    }
    const scale = Math.max(Math.abs(this.energy0), 1e-9);
    this.maxDrift = Math.max(this.maxDrift, Math.abs(e - this.energy0) / scale);
  }

  private postState(): void {
    const sim = this.sim!;
    const now = this.host.now();
    const wall = (now - this.lastPostWall) / 1000;
    const realTime = wall > 0 ? (sim.t - this.lastPostT) / wall : this.speed;
    this.lastPostWall = now;
    this.lastPostT = sim.t;
    this.host.post({
      seq: this.seq,
      type: 'state',
      playing: this.playing,
      t: sim.t,
      q: Array.from(sim.q),
      samples: this.samples,
      maxDrift: this.maxDrift,
      realTime,
      physicsSteps: this.physicsSteps,
      physicsMs: this.physicsMs,
      ...(this.dynamics?.contactForces ? { contactForces: this.contactForces(sim) } : {}),
    });
    this.samples = { t: [], q: [], energy: [] };
  }

  /** The contacts' forces at the run's state, under the torques it applies there (or none). */
  private contactForces(sim: Simulator): number[] | undefined {
    const tau = new Float64Array(sim.n);
    try {
      sim.torque(sim.q, sim.qd, tau);
      return this.dynamics!.contactForces!(sim.q, sim.qd, tau);
    } catch {
      return undefined; // (a singular pose: the run itself stops and says so)
    }
  }

  /** Runs the new equations for a while in slices, until a run starts or another load. */
  private warmUp(d: CompiledDynamics): void {
    const n = d.n;
    const q = Float64Array.from({ length: d.chart?.nq ?? n }, (_, i) => 0.3 * (i + 1));
    // a floating base upright (its quaternion unit)
    if (d.chart) q.set([0, 0, 0, 1], 3);
    const qd = Float64Array.from({ length: n }, (_, i) => 0.2 - 0.1 * i);
    const tau = new Float64Array(n);
    const out = new Float64Array(n);
    const until = this.host.now() + WARM_DELAY_MS + WARM_UP_MS;
    let length = WARM_FIRST_SLICE_MS;
    const slice = () => {
      if (this.dynamics !== d || this.sim || this.host.now() > until) return;
      const start = this.host.now();
      let count = 0;
      try {
        do {
          d.forward(q, qd, tau, out);
          d.gravity(q, out);
          count++;
        } while (this.host.now() < start + length);
        d.energy(q, qd);
      } catch {
        return; // bad numbers: the run will say so when it starts
      }
      const rate = count / ((this.host.now() - start) / 1000);
      length = WARM_SLICE_MS;
      if (rate < WARM_ENOUGH) this.host.schedule(slice, WARM_SLICE_MS);
    };
    this.host.schedule(slice, WARM_DELAY_MS);
  }
}

/**
 * The options with a constant wrench at a frame: τ_ext = Jᵀ w through the frame's generated
 * Jacobian (codegen/frame-spec.ts), added to the applied torque, so that the forward dynamics
 * solve M q̈ = τ + Jᵀ w − C q̇ − G (fd_ext).
 */
export function withWrench(options: SimulationOptions, wrench?: SimWrench): SimulationOptions {
  if (!wrench) return options;
  const kernel = instantiateFrameKernel(wrench.spec);
  const w = [...wrench.w];
  return { ...options, external: (q, out) => wrenchTorque(kernel, q, w, out) };
}
