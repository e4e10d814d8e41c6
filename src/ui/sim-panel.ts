/**
 * The 3-D view and the simulation panel: joint sliders (kinematic mode) with T_0n shown,
 * and forward dynamics integrated from the derived equations (compiled in the derivation
 * worker) at a fixed physics step in the simulation worker (worker/sim-runner.ts), apart
 * from rendering: each frame draws the latest state it sent. Play, pause, step, reset,
 * speed; torque modes, friction, PD gains; live plots of q(t) and the total energy with
 * its drift. Bad numbers stop the simulation with a message; the page keeps working.
 */
import type { DynamicsSpec } from '../numeric/compiled-dynamics';
import { physicalIssuesOfNumeric } from '../numeric/physical-consistency';
import { perVelocityCoordinate } from '../numeric/configuration';
import { frictionOptions, numericRobot, type NumericRobot } from '../numeric/numeric-robot';
import { chooseIntegrator, type Integrator, type TorqueMode } from '../numeric/simulate';
import { RobotConfigError, type RobotModel } from '../robot/types';
import { axisLabel, jointColor, positionUnit } from './chart-range';
import { el } from './dom';
import { LiveTimeChart } from './time-chart';
import { browserSimWorkerFactory, SimClient } from '../worker/sim-client';
import type { SimResponse, SimState } from '../worker/sim-protocol';
import { armPose, type ArmPose } from '../view3d/kinematics';
import { ArmScene, webglAvailable } from '../view3d/scene';
import { FrameView } from './frame-view';
import { coordinateJoints, couplingOf, uncoupledModel, type Coupling } from '../model/coupling';
import { assemble, closedChainOf, loopError, type ClosedChain } from '../numeric/closed-chain';
import { contactsOf, type Contact } from '../numeric/contact-dynamics';
import { treeCoordinates } from '../algorithms/coupled-dynamics';
import { numberField } from '../spatial/field';
import { coupledFrictionOptions } from '../numeric/coupled';

/** Counters for tests and benchmarks. */
export const simStats = { frames: 0, drawn: 0, physicsSteps: 0, physicsMs: 0, renderMs: 0 };
(globalThis as Record<string, unknown>).__dynagenSim = simStats;

const PHYSICS_DT = 1e-3;
/** While playing, the text and each plot change at most this often; the 3-D view draws every frame. */
const TEXT_INTERVAL_MS = 100;
/** The frame's typeset pose and Jacobian change at most this often while playing or dragging. */
const TYPESET_INTERVAL_MS = 500;

export class SimPanel {
  private scene: ArmScene | undefined;
  private robot: NumericRobot | undefined;
  private readonly client: SimClient;
  /** Whether the worker has compiled equations, and a run started from the page's q. */
  private loaded = false;
  /** the generated source of the loaded equations */
  private loadedSource: string | undefined;
  private started = false;
  /** The number of the request that started the current run. */
  private runSeq = 0;
  /** the configuration: a floating base's 7 first (x y z qx qy qz qw), then the joints */
  /** the simulation's coordinates: the joints, or a coupled robot's independent ones (y) */
  private q = new Float64Array(0);
  /** coupled joints (issue 33): the links' joints at q = G y + q0 */
  private coupling: Coupling | undefined;
  /** a robot's loops (issue 33): it moves in its actuated joints, the loops closed by Newton */
  private chain: ClosedChain | undefined;
  /** the tree's last assembled pose (the next one is solved from it), at the actuated q_a */
  private chainPose: readonly number[] | undefined;
  private chainAt: Float64Array | undefined;
  /** what the physics line says of the loops (written with the other text, not each frame) */
  private loopNote = '';
  /** what it says of the inertials (setModel) */
  private physicsNote = '';
  /** a robot's contacts on its tree (issue 33), and their forces in the last state */
  private contacts: Contact[] | undefined;
  private contactForces: number[] | undefined;
  /** the robot of the last setModel, for its joints' names and types */
  private model: RobotModel | undefined;
  /** where the joints start in q (7 with a floating base) */
  private at = { q: 0 };
  /** each joint's limits, stops in the simulation (undefined: none) */
  private limits: readonly (readonly [number, number] | undefined)[] = [];
  private playing = false;
  /** The latest state from the worker, not yet drawn. */
  private fresh: SimState | undefined;
  private simT = 0;
  private realTime = 1;
  /** τ = 0 and no friction in the options sent: the energy should stay constant. */
  private conservative = false;
  private readonly sliders: HTMLInputElement[] = [];
  private readonly readouts: HTMLOutputElement[] = [];
  private readonly els;
  private readonly qPlot: LiveTimeChart;
  private readonly ePlot: LiveTimeChart;
  /** a floating robot's momentum about its centre of mass */
  private readonly hPlot: LiveTimeChart;
  /** its value at the start of the run, its latest, and the largest relative change so far */
  private momentum: { first: number[]; last: number[]; maxChange: number } | undefined;
  private readonly hPlotBox: HTMLElement;
  private pose: ArmPose | undefined;
  private frameView!: FrameView;
  /** the frame readout is due (typeset at most every TEXT_INTERVAL_MS while dragging) */
  private frameTextAt = 0;
  /** The latest energy sample and the largest relative drift so far. */
  private energy: { last: number; maxDrift: number } | undefined;

  constructor(private readonly host: HTMLElement) {
    const view = el('div', { class: 'canvas-host' });
    const sliders = el('div', { class: 'sliders', role: 'group', 'aria-label': 'Joint positions' });
    const t0n = el('pre', { class: 'tmatrix', 'aria-label': 'End-effector transform T_0n' });
    const message = el('div', { class: 'sim-message', role: 'alert' });
    const physics = el('div', { class: 'sim-physics form-warnings', role: 'status' });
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
        ['auto', 'auto'],
        ['rk4', 'RK4'],
        ['symplectic', 'symplectic Euler'],
        ['implicit', 'implicit friction'],
      ],
      'auto',
    );
    const textIn = (id: string, label: string, value: string) =>
      el(
        'label',
        { for: id },
        `${label} `,
        el('input', { id, type: 'text', class: 'cell', value, 'aria-label': label }),
      );
    const qd0 = textIn('sim-qd0', 'initial q̇', '0');
    const friction = textIn('sim-friction', 'added viscous friction', '0');
    const kp = textIn('sim-kp', 'Kp', '100');
    const kd = textIn('sim-kd', 'Kd', '20');
    const target = textIn('sim-target', 'target q', '0');
    const wrench = textIn(
      'sim-wrench',
      'wrench at the frame (fx, fy, fz N, mx, my, mz N·m; base axes)',
      '0, 0, 0, 0, 0, 0',
    );
    const frames = el('input', { type: 'checkbox', id: 'sim-frames', checked: '' });
    const coms = el('input', { type: 'checkbox', id: 'sim-coms', checked: '' });
    const qChart = el('div', {
      class: 'plot',
      id: 'sim-q-plot',
      role: 'group',
      'aria-label': 'Joint positions over time',
    });
    const eChart = el('div', {
      class: 'plot',
      id: 'sim-energy-plot',
      role: 'group',
      'aria-label': 'Total energy over time',
    });
    const hChart = el('div', {
      class: 'plot',
      id: 'sim-momentum-plot',
      role: 'group',
      'aria-label': 'Momentum about the centre of mass over time (floating base)',
      hidden: '',
    });
    const drift = el('span', { id: 'sim-drift', class: 'muted' });
    const momentum = el('p', { id: 'sim-momentum', class: 'muted', hidden: '' });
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
        wrench,
        el('label', { for: 'sim-frames' }, frames, ' frames'),
        el('label', { for: 'sim-coms' }, coms, ' centres of mass'),
      ),
      message,
      physics,
      el('div', { class: 'sim-grid' }, sliders, t0n),
      el('div', { class: 'plots' }, qChart, eChart, hChart),
      drift,
      momentum,
    );
    this.els = {
      view,
      sliders,
      t0n,
      message,
      physics,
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
      wrench: wrench.querySelector('input')!,
      frames,
      coms,
      drift,
      momentum,
      time,
    };
    this.client = new SimClient(browserSimWorkerFactory(), (r) => this.receive(r));
    this.qPlot = new LiveTimeChart(qChart);
    this.ePlot = new LiveTimeChart(eChart);
    this.hPlot = new LiveTimeChart(hChart);
    this.hPlotBox = hChart;
    if (webglAvailable()) {
      try {
        this.scene = new ArmScene(view);
      } catch (e) {
        view.textContent = `The 3-D view could not start: ${(e as Error).message}`;
      }
    } else
      view.textContent =
        'The 3-D view needs WebGL, which this browser does not offer; the simulation and its plots still work.';
    this.frameView = new FrameView(
      {
        q: () => this.treeQ(),
        noDrag: () =>
          this.coupling
            ? 'The handle moves each joint on its own, and this robot couples its joints (a mimic or coupling): move the sliders instead.'
            : this.chain
              ? 'The handle moves each joint on its own, and this robot closes loops: move the sliders of its actuated joints instead.'
              : undefined,
        limits: () => ({
          lower: this.sliders.map((x) => Number(x.min)),
          upper: this.sliders.map((x) => Number(x.max)),
        }),
        moved: (done = false) => {
          this.started = false;
          // the arm at once; the sliders, text and typeset readout at most every
          // TYPESET_INTERVAL_MS while the handle is dragged, and when it is let go
          const now = performance.now();
          const text = done || now - this.frameTextAt >= TYPESET_INTERVAL_MS;
          if (text) this.frameTextAt = now;
          this.redrawScene(false);
          if (!text) return;
          this.updateSliders();
          this.frameView.update(true);
          this.updateText();
        },
        dragStart: () => this.pause(),
      },
      this.scene,
    );
    host.querySelector('.sim-grid')!.after(this.frameView.element);

    play.addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    step.addEventListener('click', () => {
      this.pause();
      if (this.ensureStarted()) this.client.send({ type: 'step' });
    });
    speed.addEventListener('change', () => {
      if (this.playing) this.client.send({ type: 'speed', speed: this.speed() });
    });
    reset.addEventListener('click', () => this.reset());
    for (const s of [
      torque,
      integrator,
      this.els.wrench,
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
    this.started = false;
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
    const issues = physicalIssuesOfNumeric(this.robot);
    this.physicsNote =
      issues.length === 0
        ? ''
        : `Its motion may be meaningless: ${issues.map((x) => x.message).join('; ')}.`;
    this.els.physics.textContent = this.physicsNote;
    this.loopNote = '';
    this.coupling = couplingOf(model);
    try {
      this.chain = closedChainOf(model);
    } catch (e) {
      this.chain = undefined;
      this.robot = undefined;
      this.message(
        e instanceof RobotConfigError
          ? `Cannot close the loops: ${e.errors[0]?.path}: ${e.errors[0]?.message}`
          : String(e),
      );
      return;
    }
    this.chainPose = this.chain?.reference;
    this.chainAt = undefined;
    try {
      this.contacts = contactsOf(model);
    } catch {
      this.contacts = undefined; // (said by the derivation)
    }
    this.contactForces = undefined;
    this.model = model;
    const n = this.chain?.active.length ?? this.coupling?.m ?? this.robot.links.length;
    const floating = this.robot.floating !== undefined;
    this.at = { q: floating ? 7 : 0 };
    if (this.q.length !== n + this.at.q) {
      this.q = new Float64Array(n + this.at.q);
      if (floating) this.q[6] = 1; // upright at the origin
    }
    this.hPlotBox.hidden = !floating;
    // the joints' limits are stops in the simulation (numeric/joint-stops.ts)
    this.limits = this.coordinates(model).map((c) => c.limits);
    this.buildSliders(model);
    // (the frames of the tree, at the joints' q(y))
    this.frameView.setModel(this.coupling ? uncoupledModel(model) : model);
    this.resetPlots();
    this.scene?.setRobot(this.robot);
    this.redrawScene();
  }

  /** The derived, compiled equations to simulate (or why there are none). */
  setDynamics(given: DynamicsSpec | undefined, why?: string): void {
    // a robot's contacts (issue 33): its own equations, held by them (numeric/contact-model.ts)
    const model = this.model;
    const spec: DynamicsSpec | undefined =
      given &&
      model?.contacts?.length &&
      (given.kind === undefined || given.kind === 'closed-form' || given.kind === 'recursion')
        ? { kind: 'contacts', n: given.n, source: `${given.source}\ncontacts`, base: given, model }
        : given;
    // the same equations again (sent early, then with the derivation): keep the run going
    if (spec && this.loaded && spec.source === this.loadedSource) return;
    this.loadedSource = spec?.source;
    this.pause();
    this.started = false;
    if (spec) this.client.send({ type: 'load', spec });
    else if (this.loaded) this.client.send({ type: 'unload' });
    this.loaded = spec !== undefined;
    this.els.play.disabled = !spec;
    this.els.step.disabled = !spec;
    if (!spec) this.message(`Nothing to simulate: ${why ?? 'derive the equations first'}`);
    else if (this.robot) this.message(''); // the arm is drawn and its equations are in
  }

  private message(text: string): void {
    this.els.message.textContent = text;
    this.els.message.hidden = text === '';
  }

  /**
   * The simulated coordinates as the sliders show them: each joint, or a coupled robot's
   * independent joints (its mimic joints follow) or a coupling matrix's y1 … ym.
   */
  private coordinates(model: RobotModel): {
    name?: string;
    type: 'R' | 'P';
    limits?: readonly [number, number];
    symbol: string;
  }[] {
    const chain = this.chain;
    // a closed chain's: its actuated joints (the passive ones follow the loops)
    if (chain)
      return chain.active.map((j) => {
        const l = model.links[j]!;
        return {
          ...(l.name !== undefined ? { name: l.name } : {}),
          type: l.type,
          ...(l.limits ? { limits: l.limits } : {}),
          symbol: `q${j + 1}`,
        };
      });
    const c = this.coupling;
    // a coordinate's symbol: its joint's q, or a coupling matrix's y
    const symbol = (k: number) =>
      c && !c.independent ? `y${k + 1}` : `q${(c?.independent?.[k] ?? k) + 1}`;
    return coordinateJoints(model.links, c).map((l, k) => ({ ...l, symbol: symbol(k) }));
  }

  /** The links' joints: this.q, or q = G y + q0 of a coupled robot's y (a base's 7 kept). */
  private treeQ(): Float64Array {
    if (this.chain) return Float64Array.from(this.closedPose());
    if (!this.coupling) return this.q;
    return Float64Array.from(treeCoordinates(numberField, this.coupling, this.q, true, this.at.q));
  }

  /**
   * A closed chain's pose at the sliders' (or the simulation's) actuated joints, from the last
   * pose, and its closure error said; where the loops cannot close there, the last pose.
   */
  private closedPose(): readonly number[] {
    const chain = this.chain!;
    // (asked for several times a frame: the view, the frame panel; solved once per q_a)
    if (this.chainAt && this.chainAt.every((x, i) => x === this.q[i])) return this.chainPose!;
    this.chainAt = Float64Array.from(this.q);
    try {
      this.chainPose = assemble(chain, this.q, this.chainPose ?? chain.reference);
      const e = loopError(chain, this.chainPose);
      this.setData('loopError', e.position.toExponential(2));
      this.loopNote = `Loops closed to ${e.position.toExponential(1)} m${chain.loops.some((l) => l.type === '6D') ? ` and ${e.angle.toExponential(1)} rad` : ''}; the passive joints follow the actuated ones.`;
    } catch (err) {
      this.loopNote = `The loops cannot close here: ${(err as Error).message}.`;
    }
    return this.chainPose ?? chain.reference;
  }

  /**
   * A robot's contacts: each force as an arrow at its frame (the ground's force on the robot,
   * world axes), and the total lift said as `data-contact-lift` (N).
   */
  private drawContacts(pose: ArmPose): void {
    const contacts = this.contacts!;
    const f = this.contactForces;
    const floating = this.robot?.floating !== undefined;
    let row = 0;
    let lift = 0;
    const arrows = contacts.map((c) => {
      // (a floating tree's link 0 is the base, pose.frames[0]; a fixed one's link i is frame i + 1)
      const at = framePoint(pose, floating ? c.frame.link : c.frame.link + 1, c.frame.placement.p);
      const force = f ? [f[row]!, f[row + 1]!, f[row + 2]!] : [0, 0, 0];
      lift += force[2]!;
      row += c.type === '3D' ? 3 : 6;
      return { at, force };
    });
    if (f) this.setData('contactLift', lift.toFixed(3));
    this.scene?.setContactForces(arrows);
  }

  /** Each loop's two frames' origins in the drawn pose (T_0i for link i − 1, row-major). */
  private cutPoints(pose: ArmPose): [number[], number[]][] {
    return this.chain!.loops.map((l) => [
      framePoint(pose, l.a.link + 1, l.a.placement.p),
      framePoint(pose, l.b.link + 1, l.b.placement.p),
    ]);
  }

  private buildSliders(model: RobotModel): void {
    this.sliders.length = 0;
    this.readouts.length = 0;
    const rows = this.coordinates(model).map((l, i) => {
      const [lo, hi] = l.limits ?? (l.type === 'R' ? [-Math.PI, Math.PI] : [0, 1]);
      const id = `q-slider-${i + 1}`;
      const s = el('input', {
        type: 'range',
        id,
        min: String(lo),
        max: String(hi),
        step: '0.001',
        'aria-label': `${this.coupling ? `Coordinate ${i + 1}, ${l.symbol}` : `Joint ${i + 1}`}${l.name ? ` (${l.name})` : ''} position (${l.type === 'R' ? 'rad' : 'm'})`,
      });
      const k = this.at.q + i;
      s.value = String(Math.min(hi, Math.max(lo, this.q[k] ?? 0)));
      this.q[k] = Number(s.value);
      const out = el('output', { id: `q-readout-${i + 1}`, for: id, text: this.q[k]!.toFixed(3) });
      s.addEventListener('input', () => {
        this.q[k] = Number(s.value);
        out.textContent = this.q[k]!.toFixed(3);
        this.started = false;
        this.redrawScene();
      });
      this.sliders.push(s);
      this.readouts.push(out);
      // named after the URDF's joint where the robot has names (q3 in its tooltip)
      const label = el('label', {
        for: id,
        text: l.name ?? l.symbol,
        title: l.name ? `${l.symbol}: ${l.name}` : l.symbol,
      });
      return el('div', { class: 'slider' }, label, s, out);
    });
    this.els.sliders.replaceChildren(...rows);
    this.els.sliders.classList.toggle(
      'named',
      model.links.some((l) => l.name !== undefined),
    );
  }

  /** One number per joint from a field (one number: the same for every joint). */
  private list(input: HTMLInputElement, label: string): number[] | undefined {
    const n = this.q.length - this.at.q;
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

  /** The simulation's options and the wrench at the chosen frame, read from the fields once. */
  private settings() {
    const friction = this.list(this.els.friction, 'added viscous friction');
    const kp = this.list(this.els.kp, 'Kp');
    const kd = this.list(this.els.kd, 'Kd');
    const target = this.list(this.els.target, 'target q');
    const w = this.els.wrench.value.split(',').map((x) => Number(x.trim()));
    if (w.length !== 6 || !w.every(Number.isFinite)) {
      this.message(
        'wrench at the frame: enter six numbers separated by commas (fx, fy, fz in N, mx, my, mz in N·m)',
      );
      return undefined;
    }
    if (!friction || !kp || !kd || !target) return undefined;
    // the robot's own friction (its `friction` entries) plus what the field adds
    const all = this.robot ? this.friction(friction) : { friction, coulomb: [] };
    if (!all) return undefined;
    if (this.chain && w.some((x) => x !== 0)) {
      this.message('wrench at the frame: not yet for closed loops; leave it 0');
      return undefined;
    }
    if (this.coupling && w.some((x) => x !== 0)) {
      this.message(
        'wrench at the frame: not yet for coupled joints (a mimic or coupling); leave it 0',
      );
      return undefined;
    }
    // a floating base's six velocity coordinates first: no gains, no target
    const pad = (x: number[]) => this.pad(x);
    // through the chosen frame's generated Jacobian; none when it is zero
    const spec = this.frameView.kernelSpec;
    const wrench = spec && w.some((x) => x !== 0) ? { spec, w } : undefined;
    const options = {
      dt: PHYSICS_DT,
      torque: this.els.torque.value as TorqueMode,
      // auto: the implicit friction step when there is friction (stiff damping), else RK4
      integrator: chooseIntegrator(
        this.els.integrator.value as Integrator | 'auto',
        all.friction,
        all.coulomb,
      ),
      ...all,
      kp: pad(kp),
      kd: pad(kd),
      target: pad(target),
      // (the stops act on the free robot's M: off while contacts hold it, as on the command line)
      ...(this.limits.some((l) => l !== undefined) && !this.contacts
        ? { limits: this.limits }
        : {}),
    };
    return { options, ...(wrench ? { wrench } : {}) };
  }

  /** Per simulated coordinate: a floating base's six first (none for the others). */
  private pad(x: number[]): number[] {
    return this.robot?.floating ? perVelocityCoordinate(this.robot, x) : x;
  }

  /** The robot's friction (plus the field's viscous), per simulated coordinate. */
  private friction(extra: number[]): { friction: number[]; coulomb: number[] } | undefined {
    // a closed chain's actuated joints' own (its passive joints' act in its model)
    if (this.chain) {
      const own = frictionOptions(this.robot!);
      return {
        friction: this.chain.active.map((j, i) => own.friction[j]! + (extra[i] ?? 0)),
        coulomb: this.chain.active.map((j) => own.coulomb[j]!),
      };
    }
    if (!this.coupling) return frictionOptions(this.robot!, extra);
    const own = frictionOptions(this.robot!);
    try {
      const y = coupledFrictionOptions(this.coupling, own.friction, own.coulomb);
      // (a floating base's six first, without friction)
      const lead = y.friction.length - extra.length;
      return { ...y, friction: y.friction.map((f, j) => f + (extra[j - lead] ?? 0)) };
    } catch (e) {
      this.message((e as Error).message);
      return undefined;
    }
  }

  private speed(): number {
    return Number(this.els.speed.value) || 1;
  }

  private applyOptions(): void {
    const set = this.settings();
    if (!set || !this.started) return;
    this.client.send({ type: 'options', ...set });
    this.conservative = isConservative(set.options) && !set.wrench;
  }

  /** Starts a run in the worker from the sliders' q and the initial q̇, unless one is going. */
  private ensureStarted(): boolean {
    if (this.started) return true;
    if (!this.loaded) {
      this.message(
        'Nothing to simulate yet: the equations are still being derived, or some symbol has no number.',
      );
      return false;
    }
    const set = this.settings();
    const qd0 = this.list(this.els.qd0, 'initial q̇');
    if (!set || !qd0) return false;
    const v0 = this.pad(qd0);
    this.runSeq = this.client.send({ type: 'start', q0: Array.from(this.q), qd0: v0, ...set });
    this.conservative = isConservative(set.options) && !set.wrench;
    this.started = true;
    this.message('');
    this.resetPlots();
    this.simT = 0;
    this.realTime = 1;
    this.energy = undefined;
    this.momentum = undefined;
    return true;
  }

  /** Empty plots for the current robot: one line per joint, q in rad or m; the energy in J. */
  private resetPlots(): void {
    const shown = this.model ? this.coordinates(this.model) : [];
    const types = shown.map((l) => l.type);
    this.qPlot.reset({
      yLabel: axisLabel('q', types.map(positionUnit)),
      lines: shown.map((l, i) => ({
        label: `${l.symbol} (${positionUnit(l.type)})`,
        color: jointColor(i),
      })),
    });
    this.ePlot.reset({
      yLabel: 'energy (J)',
      lines: [{ label: 'kinetic + potential (J)', color: '#1d4e89' }],
    });
    this.hPlot.reset({
      yLabel: 'momentum h_G',
      lines: ['lx', 'ly', 'lz (N·s)', 'kx', 'ky', 'kz (N·m·s)'].map((label, k) => ({
        label,
        color: jointColor(k),
      })),
    });
  }

  private play(): void {
    if (!this.ensureStarted()) return;
    this.client.send({ type: 'play', speed: this.speed() });
    this.playing = true;
    this.els.play.textContent = 'Pause';
    this.sliders.forEach((s) => (s.disabled = true));
  }

  private pause(): void {
    if (this.playing) this.client.send({ type: 'pause' });
    this.showPaused();
  }

  private showPaused(): void {
    this.playing = false;
    this.els.play.textContent = 'Play';
    this.sliders.forEach((s) => (s.disabled = false));
  }

  private reset(): void {
    this.pause();
    this.started = false;
    this.q.fill(0);
    if (this.at.q > 0) this.q[6] = 1; // a floating base upright at the origin
    this.sliders.forEach((s, i) => {
      s.value = String(Math.min(Number(s.max), Math.max(Number(s.min), 0)));
      this.q[this.at.q + i] = Number(s.value);
      this.readouts[i]!.textContent = this.q[this.at.q + i]!.toFixed(3);
    });
    this.simT = 0;
    this.message('');
    this.redrawScene();
  }

  /** A data attribute on the panel, written only when it changes (a write restyles). */
  private setData(key: string, value: string): void {
    if (this.host.dataset[key] !== value) this.host.dataset[key] = value;
  }

  private receive(r: SimResponse): void {
    // where the physics runs, for tests: the worker, or the page if the browser refused it
    this.setData('simWorker', String(this.client.usesWorker));
    if (r.type === 'stopped') {
      if (r.seq < this.runSeq) return; // about a run the page has since replaced
      this.started = false;
      this.showPaused();
      this.setData('sim', 'stopped');
      this.message(r.reason);
    } else if (r.type === 'state') {
      // a state made before the page's latest request (a pause, new options) is stale
      if (r.seq !== this.client.seq) return;
      this.q.set(r.q);
      this.simT = r.t;
      this.realTime = 0.9 * this.realTime + 0.1 * r.realTime;
      simStats.physicsSteps = r.physicsSteps;
      simStats.physicsMs = r.physicsMs;
      const { t, q, energy, hg } = r.samples;
      for (let k = 0; k < t.length; k++) {
        this.qPlot.push(t[k]!, this.at.q > 0 ? q[k]!.slice(this.at.q) : q[k]!);
        this.ePlot.push(t[k]!, [energy[k]!]);
        if (hg) {
          this.hPlot.push(t[k]!, hg[k]!);
          this.noteMomentum(hg[k]!);
        }
      }
      this.setData('sim', r.playing ? 'playing' : 'paused');
      this.contactForces = r.contactForces;
      this.fresh = r;
      if (!r.playing) this.drawState(true);
    }
  }

  /** The latest state: the arm now; while playing, the text and plots by `domJobs`. */
  private drawState(all: boolean): void {
    const r = this.fresh;
    if (!r) return;
    this.fresh = undefined;
    const last = r.samples.energy[r.samples.energy.length - 1];
    if (last !== undefined) this.energy = { last, maxDrift: r.maxDrift };
    this.redrawScene(all);
    if (all) this.drawPlots();
  }

  /** The sliders follow the simulated q. */
  private updateSliders(): void {
    this.sliders.forEach((s, i) => (s.value = String(this.q[this.at.q + i])));
  }

  /** The readouts, time, T_0n and energy. */
  private updateText(): void {
    if (this.chain)
      this.els.physics.textContent = [this.physicsNote, this.loopNote].filter(Boolean).join(' ');
    this.readouts.forEach((o, i) => (o.textContent = this.q[this.at.q + i]!.toFixed(3)));
    const slow = this.playing && this.realTime < 0.8 * this.speed();
    this.els.time.textContent = `t = ${this.simT.toFixed(3)} s${slow ? ` (running at ${this.realTime.toFixed(2)}× real time)` : ''}`;
    if (this.pose && this.robot) {
      const T = this.pose.frames[this.pose.frames.length - 1]!;
      const f = (x: number) => (Math.abs(x) < 5e-13 ? 0 : x).toFixed(4).padStart(8);
      const base =
        this.at.q > 0
          ? `base at (${[0, 1, 2].map((k) => this.q[k]!.toFixed(4)).join(', ')}),\nquaternion (${[3, 4, 5, 6].map((k) => this.q[k]!.toFixed(4)).join(', ')})\n`
          : '';
      this.els.t0n.textContent = `${base}T0${this.robot.links.length} =\n${[0, 1, 2, 3].map((r) => `[${[0, 1, 2, 3].map((c) => f(T[r * 4 + c]!)).join(' ')} ]`).join('\n')}`;
    }
    if (this.energy && this.started) {
      const { last, maxDrift } = this.energy;
      this.els.drift.textContent = `energy ${last.toPrecision(8)} J; largest relative drift from the start ${maxDrift.toExponential(2)}${this.conservative ? ' (τ = 0, no friction: energy should be conserved)' : ''}`;
    }
    const h = this.momentum;
    this.els.momentum.hidden = !h || !this.started;
    if (h && this.started) {
      const v = (a: number) =>
        h.last
          .slice(a, a + 3)
          .map((x) => x.toPrecision(6))
          .join(', ');
      this.els.momentum.textContent = `momentum about the centre of mass: linear (${v(0)}) N·s, angular (${v(3)}) N·m·s; largest relative change from the start ${h.maxChange.toExponential(2)}`;
    }
  }

  /** The momentum's change since the start, relative to its size (0 while it is conserved). */
  private noteMomentum(h: number[]): void {
    const m = (this.momentum ??= { first: h, last: h, maxChange: 0 });
    m.last = h;
    const scale = Math.max(1e-9, ...m.first.map(Math.abs));
    const change = Math.max(...h.map((x, k) => Math.abs(x - m.first[k]!))) / scale;
    m.maxChange = Math.max(m.maxChange, change);
  }

  private drawPlots(): void {
    this.qPlot.draw();
    this.ePlot.draw();
    if (this.at.q > 0) this.hPlot.draw();
  }

  /** The arm at this.q; with `text`, the sliders and text too. */
  private redrawScene(text = true): void {
    if (!this.robot) return;
    if (this.scene) {
      this.scene.showFrames = this.els.frames.checked;
      this.scene.showComs = this.els.coms.checked;
    }
    const q = this.treeQ();
    this.pose = this.scene?.setJoints(q) ?? armPose(this.robot, q);
    if (this.chain && this.scene) this.scene.setLoops(this.cutPoints(this.pose));
    if (this.contacts) this.drawContacts(this.pose);
    this.frameView.update(text);
    if (!text) return;
    this.updateSliders();
    this.updateText();
  }

  /**
   * While playing, the page's other updates (each makes the browser repaint part of the
   * page) run at most one a frame, the most overdue first: together in one frame they
   * made it miss its deadline with software rendering (measured with `npm run bench:page`).
   */
  private readonly domJobs = [
    { run: () => this.updateText(), every: TEXT_INTERVAL_MS, last: 0 },
    { run: () => this.frameView.update(true), every: TYPESET_INTERVAL_MS, last: 0 },
    { run: () => this.updateSliders(), every: TEXT_INTERVAL_MS, last: 0 },
    { run: () => this.qPlot.draw(), every: TEXT_INTERVAL_MS, last: 0 },
    { run: () => this.ePlot.draw(), every: TEXT_INTERVAL_MS, last: 0 },
    { run: () => this.at.q > 0 && this.hPlot.draw(), every: TEXT_INTERVAL_MS, last: 0 },
  ];

  private frame(now: number): void {
    simStats.frames++;
    if (this.fresh) this.drawState(!this.playing);
    if (this.playing) {
      let due: (typeof this.domJobs)[number] | undefined;
      for (const job of this.domJobs) {
        if (now - job.last >= job.every && (!due || job.last + job.every < due.last + due.every))
          due = job;
      }
      if (due) {
        due.last = now;
        due.run();
      }
    }
    const t1 = performance.now();
    if (this.scene?.render()) simStats.drawn++;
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

/** τ = 0 and no friction at all: the energy should stay constant. */
function isConservative(o: {
  torque: TorqueMode;
  friction: readonly number[];
  coulomb: readonly number[];
}): boolean {
  return o.torque === 'zero' && [...o.friction, ...o.coulomb].every((b) => b === 0);
}

/** A point fixed in frame `i` of the drawn pose (T_0i row-major), in base coordinates. */
function framePoint(pose: ArmPose, i: number, p: readonly number[]): number[] {
  const T = pose.frames[i]!;
  return [0, 1, 2].map(
    (r) => T[4 * r]! * p[0]! + T[4 * r + 1]! * p[1]! + T[4 * r + 2]! * p[2]! + T[4 * r + 3]!,
  );
}
