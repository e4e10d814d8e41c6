/**
 * The 3-D view and the simulation panel: joint sliders (kinematic mode) with T_0n shown,
 * and forward dynamics integrated from the derived equations (compiled in the worker,
 * instantiated here) at a fixed physics step in a loop apart from rendering ("Fix Your
 * Timestep"); play, pause, step, reset, speed; torque modes, friction, PD gains; live plots
 * of q(t) and the total energy with its drift. Bad numbers stop the simulation with a
 * message; the page keeps working.
 */
import {
  instantiate,
  SingularInertiaError,
  type CompiledDynamics,
  type DynamicsSpec,
} from '../numeric/compiled-dynamics';
import { numericRobot, type NumericRobot } from '../numeric/numeric-robot';
import { SimulationError, Simulator, type Integrator, type TorqueMode } from '../numeric/simulate';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { el } from '../ui/dom';
import { armPose } from './kinematics';
import { LinePlot } from './plot';
import { ArmScene, webglAvailable } from './scene';

/** Counters for tests and benchmarks. */
export const simStats = { frames: 0, physicsSteps: 0, physicsMs: 0, renderMs: 0 };
(globalThis as Record<string, unknown>).__dynagenSim = simStats;

const PHYSICS_DT = 1e-3;
const MAX_STEPS_PER_FRAME = 250;
/** Text readouts change at most this often while playing (text forces layout; the 3-D view and plots draw every frame). */
const TEXT_INTERVAL_MS = 100;

export class SimPanel {
  private scene: ArmScene | undefined;
  private robot: NumericRobot | undefined;
  private dynamics: CompiledDynamics | undefined;
  private sim: Simulator | undefined;
  private q = new Float64Array(0);
  private playing = false;
  private last = 0;
  private acc = 0;
  private e0 = 0;
  private maxDrift = 0;
  private readonly sliders: HTMLInputElement[] = [];
  private readonly readouts: HTMLOutputElement[] = [];
  private readonly els;
  private readonly qPlot: LinePlot;
  private readonly ePlot: LinePlot;
  private nextSample = 0;
  private lastText = 0;
  private lastPlot = 0;

  constructor(private readonly host: HTMLElement) {
    const view = el('div', { class: 'canvas-host' });
    const sliders = el('div', { class: 'sliders', role: 'group', 'aria-label': 'Joint positions' });
    const t0n = el('pre', { class: 'tmatrix', 'aria-label': 'End-effector transform T_0n' });
    const message = el('div', { class: 'sim-message', role: 'alert' });
    const play = el('button', { type: 'button', id: 'sim-play', text: 'Play' });
    const step = el('button', { type: 'button', id: 'sim-step', text: 'Step' });
    const reset = el('button', { type: 'button', id: 'sim-reset', text: 'Reset' });
    const speed = selectEl(
      'sim-speed',
      'Simulation speed',
      [
        ['0.1', '0.1×'],
        ['0.25', '0.25×'],
        ['0.5', '0.5×'],
        ['1', '1×'],
        ['2', '2×'],
      ],
      '1',
    );
    const torque = selectEl(
      'sim-torque',
      'Torque',
      [
        ['zero', 'τ = 0 (free)'],
        ['gravity', 'τ = G(q) (floats)'],
        ['pd', 'PD to target + G'],
      ],
      'zero',
    );
    const integrator = selectEl(
      'sim-integrator',
      'Integrator',
      [
        ['rk4', 'RK4'],
        ['symplectic', 'symplectic Euler'],
      ],
      'rk4',
    );
    const textIn = (id: string, label: string, value: string) =>
      el(
        'label',
        { for: id },
        `${label} `,
        el('input', { id, type: 'text', class: 'cell', value, 'aria-label': label }),
      );
    const qd0 = textIn('sim-qd0', 'initial q̇', '0');
    const friction = textIn('sim-friction', 'viscous friction', '0');
    const kp = textIn('sim-kp', 'Kp', '100');
    const kd = textIn('sim-kd', 'Kd', '20');
    const target = textIn('sim-target', 'target q', '0');
    const frames = el('input', { type: 'checkbox', id: 'sim-frames', checked: '' });
    const coms = el('input', { type: 'checkbox', id: 'sim-coms', checked: '' });
    const qCanvas = el('canvas', {
      width: '420',
      height: '120',
      'aria-label': 'Joint positions over time',
    });
    const eCanvas = el('canvas', {
      width: '420',
      height: '120',
      'aria-label': 'Total energy over time',
    });
    const drift = el('span', { id: 'sim-drift', class: 'muted' });
    const time = el('span', { id: 'sim-time', class: 'muted' });
    host.replaceChildren(
      el('h3', { text: 'Arm and simulation' }),
      view,
      el(
        'div',
        { class: 'sim-controls', role: 'group', 'aria-label': 'Simulation' },
        play,
        step,
        reset,
        el('label', {}, 'speed ', speed),
        el('label', {}, 'torque ', torque),
        el('label', {}, 'integrator ', integrator),
        time,
      ),
      el(
        'div',
        { class: 'sim-controls' },
        qd0,
        friction,
        kp,
        kd,
        target,
        el('label', { for: 'sim-frames' }, frames, ' frames'),
        el('label', { for: 'sim-coms' }, coms, ' centres of mass'),
      ),
      message,
      el('div', { class: 'sim-grid' }, sliders, t0n),
      el('div', { class: 'plots' }, qCanvas, eCanvas),
      drift,
    );
    this.els = {
      view,
      sliders,
      t0n,
      message,
      play,
      step,
      reset,
      speed,
      torque,
      integrator,
      qd0: qd0.querySelector('input')!,
      friction: friction.querySelector('input')!,
      kp: kp.querySelector('input')!,
      kd: kd.querySelector('input')!,
      target: target.querySelector('input')!,
      frames,
      coms,
      drift,
      time,
    };
    this.qPlot = new LinePlot(qCanvas, 'q(t)');
    this.ePlot = new LinePlot(eCanvas, 'total energy (kinetic + potential)');
    if (webglAvailable()) {
      try {
        this.scene = new ArmScene(view);
      } catch (e) {
        view.textContent = `The 3-D view could not start: ${(e as Error).message}`;
      }
    } else
      view.textContent =
        'The 3-D view needs WebGL, which this browser does not offer; the simulation and its plots still work.';

    play.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    step.addEventListener('click', () => {
      this.pause();
      if (this.ensureSim()) this.advance(1);
    });
    reset.addEventListener('click', () => this.reset());
    for (const s of [
      torque,
      integrator,
      this.els.friction,
      this.els.kp,
      this.els.kd,
      this.els.target,
    ])
      s.addEventListener('change', () => this.applyOptions());
    frames.addEventListener('change', () => this.redrawScene());
    coms.addEventListener('change', () => this.redrawScene());
    requestAnimationFrame((t) => this.frame(t));
  }

  /** A new robot (after an edit): redraw it; simulation waits for its derived equations. */
  setModel(model: RobotModel): void {
    this.pause();
    this.sim = undefined;
    this.dynamics = undefined;
    try {
      this.robot = numericRobot(model);
    } catch (e) {
      this.robot = undefined;
      this.message(
        e instanceof RobotConfigError
          ? `Cannot draw the arm: ${e.errors[0]?.path}: ${e.errors[0]?.message}`
          : String(e),
      );
      return;
    }
    this.message('');
    const n = this.robot.links.length;
    if (this.q.length !== n) this.q = new Float64Array(n);
    this.buildSliders(model);
    this.scene?.setRobot(this.robot);
    this.redrawScene();
  }

  /** The derived, compiled equations to simulate (or why there are none). */
  setDynamics(spec: DynamicsSpec | undefined, why?: string): void {
    this.pause();
    this.sim = undefined;
    this.dynamics = spec ? instantiate(spec) : undefined;
    this.els.play.disabled = !spec;
    this.els.step.disabled = !spec;
    if (!spec) this.message(`Nothing to simulate: ${why ?? 'derive the equations first'}`);
  }

  private message(text: string): void {
    this.els.message.textContent = text;
    this.els.message.hidden = text === '';
  }

  private buildSliders(model: RobotModel): void {
    this.sliders.length = 0;
    this.readouts.length = 0;
    const rows = model.links.map((l, i) => {
      const [lo, hi] = l.limits ?? (l.type === 'R' ? [-Math.PI, Math.PI] : [0, 1]);
      const id = `q-slider-${i + 1}`;
      const s = el('input', {
        type: 'range',
        id,
        min: String(lo),
        max: String(hi),
        step: '0.001',
        'aria-label': `Joint ${i + 1} position (${l.type === 'R' ? 'rad' : 'm'})`,
      });
      s.value = String(Math.min(hi, Math.max(lo, this.q[i] ?? 0)));
      this.q[i] = Number(s.value);
      const out = el('output', { id: `q-readout-${i + 1}`, for: id, text: this.q[i]!.toFixed(3) });
      s.addEventListener('input', () => {
        this.q[i] = Number(s.value);
        out.textContent = this.q[i]!.toFixed(3);
        this.sim = undefined;
        this.redrawScene();
      });
      this.sliders.push(s);
      this.readouts.push(out);
      return el('div', { class: 'slider' }, el('label', { for: id, text: `q${i + 1}` }), s, out);
    });
    this.els.sliders.replaceChildren(...rows);
  }

  private list(input: HTMLInputElement, label: string): number[] | undefined {
    const n = this.q.length;
    const parts = input.value.split(',').map((x) => x.trim());
    const values = parts.map(Number);
    if (parts.some((p) => p === '') || values.some((v) => !Number.isFinite(v))) {
      this.message(`${label}: enter a number, or ${n} numbers separated by commas`);
      return undefined;
    }
    if (values.length === 1) return new Array<number>(n).fill(values[0]!);
    if (values.length !== n) {
      this.message(`${label}: needs 1 or ${n} numbers, got ${values.length}`);
      return undefined;
    }
    return values;
  }

  private options() {
    const friction = this.list(this.els.friction, 'viscous friction');
    const kp = this.list(this.els.kp, 'Kp');
    const kd = this.list(this.els.kd, 'Kd');
    const target = this.list(this.els.target, 'target q');
    if (!friction || !kp || !kd || !target) return undefined;
    return {
      dt: PHYSICS_DT,
      torque: this.els.torque.value as TorqueMode,
      integrator: this.els.integrator.value as Integrator,
      friction,
      kp,
      kd,
      target,
    };
  }

  private applyOptions(): void {
    const o = this.options();
    if (o && this.sim) this.sim.options = o;
  }

  private ensureSim(): boolean {
    if (this.sim) return true;
    if (!this.dynamics) {
      this.message(
        'Nothing to simulate yet: the equations are still being derived, or some symbol has no number.',
      );
      return false;
    }
    const o = this.options();
    const qd0 = this.list(this.els.qd0, 'initial q̇');
    if (!o || !qd0) return false;
    try {
      this.sim = new Simulator(this.dynamics, this.q, qd0, o);
      this.e0 = this.sim.energy();
    } catch (e) {
      this.message(`The simulation cannot start: ${(e as Error).message}`);
      return false;
    }
    this.maxDrift = 0;
    this.message('');
    this.qPlot.clear(this.q.length);
    this.ePlot.clear(1);
    this.nextSample = 0;
    this.sample();
    return true;
  }

  private play(): void {
    if (!this.ensureSim()) return;
    this.playing = true;
    this.last = performance.now();
    this.acc = 0;
    this.els.play.textContent = 'Pause';
    this.sliders.forEach((s) => (s.disabled = true));
  }

  private pause(): void {
    this.playing = false;
    this.els.play.textContent = 'Play';
    this.sliders.forEach((s) => (s.disabled = false));
  }

  private reset(): void {
    this.pause();
    this.sim = undefined;
    this.q.fill(0);
    this.sliders.forEach((s, i) => {
      s.value = String(Math.min(Number(s.max), Math.max(Number(s.min), 0)));
      this.q[i] = Number(s.value);
      this.readouts[i]!.textContent = this.q[i]!.toFixed(3);
    });
    this.message('');
    this.redrawScene();
  }

  private sample(): void {
    const sim = this.sim!;
    if (sim.t + 1e-12 < this.nextSample) return;
    this.nextSample = sim.t + 0.01;
    const e = sim.energy();
    this.qPlot.push(sim.t, sim.q);
    this.ePlot.push(sim.t, [e]);
    const scale = Math.max(Math.abs(this.e0), 1e-9);
    this.maxDrift = Math.max(this.maxDrift, Math.abs(e - this.e0) / scale);
    if (performance.now() - this.lastText < TEXT_INTERVAL_MS && this.playing) return;
    this.els.drift.textContent = `energy ${e.toPrecision(8)} J; largest relative drift from the start ${this.maxDrift.toExponential(2)}${sim.options.torque === 'zero' && (sim.options.friction ?? []).every((b) => b === 0) ? ' (τ = 0, no friction: energy should be conserved)' : ''}`;
  }

  private advance(steps: number): void {
    const sim = this.sim!;
    try {
      for (let k = 0; k < steps; k++) {
        sim.step();
        simStats.physicsSteps++;
        this.sample();
      }
    } catch (e) {
      this.pause();
      this.sim = undefined;
      const why =
        e instanceof SimulationError || e instanceof SingularInertiaError
          ? e.message
          : `unexpected error: ${(e as Error).message}`;
      this.message(`The simulation stopped: ${why}`);
    }
    this.q.set(sim.q);
    this.redrawScene(!this.playing || performance.now() - this.lastText > TEXT_INTERVAL_MS);
  }

  /** The text readouts (sliders, T_0n, time): at most every TEXT_INTERVAL_MS while playing. */
  private updateText(): void {
    this.lastText = performance.now();
    this.sliders.forEach((s, i) => (s.value = String(this.q[i])));
    this.readouts.forEach((o, i) => (o.textContent = this.q[i]!.toFixed(3)));
    if (this.sim) this.els.time.textContent = `t = ${this.sim.t.toFixed(3)} s`;
  }

  private redrawScene(text = true): void {
    if (!this.robot) return;
    if (this.scene) {
      this.scene.showFrames = this.els.frames.checked;
      this.scene.showComs = this.els.coms.checked;
    }
    const pose = this.scene?.setJoints(this.q) ?? armPose(this.robot, this.q);
    if (!text) return;
    this.updateText();
    const T = pose.frames[pose.frames.length - 1]!;
    const f = (x: number) => (Math.abs(x) < 5e-13 ? 0 : x).toFixed(4).padStart(8);
    this.els.t0n.textContent = `T0${this.robot.links.length} =\n${[0, 1, 2, 3].map((r) => `[${[0, 1, 2, 3].map((c) => f(T[r * 4 + c]!)).join(' ')} ]`).join('\n')}`;
  }

  private frame(now: number): void {
    simStats.frames++;
    if (this.playing && this.sim) {
      const speed = Number(this.els.speed.value) || 1;
      this.acc += (Math.min(100, now - this.last) / 1000) * speed;
      let steps = Math.floor(this.acc / PHYSICS_DT + 1e-9);
      this.acc -= steps * PHYSICS_DT;
      if (steps > MAX_STEPS_PER_FRAME) {
        steps = MAX_STEPS_PER_FRAME; // too slow for real time: run slower rather than freeze
        this.acc = 0;
      }
      if (steps > 0) {
        const t0 = performance.now();
        this.advance(steps);
        simStats.physicsMs += performance.now() - t0;
      }
    }
    this.last = now;
    // the plots scroll slowly: redrawing them at the text rate is enough
    if (now - this.lastPlot > TEXT_INTERVAL_MS / 2) {
      this.lastPlot = now;
      this.qPlot.draw();
      this.ePlot.draw();
    }
    const t1 = performance.now();
    this.scene?.render();
    simStats.renderMs += performance.now() - t1;
    requestAnimationFrame((t) => this.frame(t));
  }
}

function selectEl(
  id: string,
  label: string,
  options: [string, string][],
  value: string,
): HTMLSelectElement {
  const s = el('select', { id, 'aria-label': label });
  for (const [v, t] of options) s.append(el('option', { value: v, text: t }));
  s.value = value;
  return s;
}
