/**
 * The chosen frame in the 3-D view (issue 31 part 6): a list of the robot's frames (its
 * `frames`, a URDF's links, `link1` … `linkN`); the chosen one's pose ⁰T_F and Jacobian
 * (base axes about its origin) typeset at the current q with its manipulability; its axes
 * and velocity manipulability ellipsoid drawn, following the arm live; and dragging its
 * handle moves the arm by damped least-squares inverse kinematics within the joint limits.
 * Everything runs the frame's generated code (codegen/frame-spec.ts, numeric/frame-kernel.ts).
 */
import { frameSpec } from '../codegen/frame-spec';
import {
  dlsStep,
  instantiateFrameKernel,
  manipulabilityEllipsoid,
  type FrameKernel,
  type FrameKernelSpec,
} from '../numeric/frame-kernel';
import { defaultFrameName } from '../robot/frame-names';
import { RobotConfigError, type RobotModel } from '../robot/types';
import type { ArmScene } from '../view3d/scene';
import { el } from './dom';
import { renderMath } from './katex-adapter';

/** For tests and benchmarks: where the chosen frame is, and the latest drag's target. */
export const frameStats: {
  frame?: string;
  pos?: number[];
  handle?: [number, number];
  target?: number[];
  drags: number;
  ikMs: number;
} = { drags: 0, ikMs: 0 };
(globalThis as Record<string, unknown>).__dynagenFrame = frameStats;

/** DLS iterations per pointer move, and the damping λ (m). */
const IK_ITERATIONS = 12;
const IK_DAMPING = 0.02;

/** Runs `f` when the page is idle (within 300 ms). */
function idle(f: () => void): void {
  if ('requestIdleCallback' in globalThis) requestIdleCallback(f, { timeout: 300 });
  else setTimeout(f, 50);
}

export interface FrameHost {
  /** the joint values (the panel's current array), changed in place by a drag */
  q(): Float64Array;
  readonly limits: () => { lower: number[]; upper: number[] };
  /** the joints moved by a drag: redraw, sliders follow (`done`: the drag ended) */
  moved(done?: boolean): void;
  /** a drag starts: stop the simulation first */
  dragStart(): void;
  /**
   * Why the handle cannot be dragged, if it cannot: coupled joints (issue 33), whose
   * inverse kinematics would move each joint on its own
   */
  readonly noDrag?: () => string | undefined;
}

export class FrameView {
  readonly element: HTMLElement;
  private readonly select: HTMLSelectElement;
  private readonly info: HTMLElement;
  private readonly message: HTMLElement;
  private model: RobotModel | undefined;
  private kernel: FrameKernel | undefined;
  private spec: FrameKernelSpec | undefined;
  private dragging: { pointer: number; depth: number[] } | undefined;
  private typesetFor = '';
  private names: string[] = [];
  /** the latest setModel's number (an idle choice made for an older robot is dropped) */
  private pending = 0;
  private typesetDue:
    { R: Float64Array; pos: Float64Array; J: Float64Array; radii: number[] } | undefined;

  constructor(
    private readonly host: FrameHost,
    private readonly scene: ArmScene | undefined,
  ) {
    this.select = el('select', { id: 'frame-select', 'aria-label': 'Frame' });
    this.select.addEventListener('change', () => this.choose(this.select.value));
    this.info = el('div', { class: 'frame-info', id: 'frame-info', 'aria-live': 'off' });
    this.message = el('div', { class: 'muted', id: 'frame-message' });
    this.element = el(
      'div',
      { class: 'frame-view', role: 'group', 'aria-label': 'Frames' },
      el(
        'label',
        { for: 'frame-select', title: 'click a link in the view to choose its frame' },
        'frame ',
        this.select,
      ),
      el('span', {
        class: 'muted',
        text: ' drag the yellow handle to move the arm (inverse kinematics)',
      }),
      this.message,
      this.info,
    );
    const canvas = scene?.renderer.domElement;
    if (canvas) {
      canvas.addEventListener('pointerdown', (e) => this.pointerDown(e));
      canvas.addEventListener('pointermove', (e) => this.pointerMove(e));
      canvas.addEventListener('pointerup', (e) => this.pointerUp(e));
      canvas.addEventListener('pointercancel', (e) => this.pointerUp(e));
    }
  }

  /** A new robot: its frames listed, the tool (or the one chosen before, if it is there) chosen. */
  setModel(model: RobotModel): void {
    this.model = model;
    const names = [
      ...(model.frames ?? []).map((f) => f.name),
      ...model.links.map((_, i) => `link${i + 1}`),
    ];
    // the same robot edited keeps its chosen frame; another robot starts at its tool
    const same = names.join('\n') === this.names.join('\n');
    this.names = names;
    const keep =
      same && names.includes(this.select.value) ? this.select.value : defaultFrameName(model);
    this.select.replaceChildren(...names.map((f) => el('option', { value: f, text: f })));
    this.select.value = keep;
    // its code made and typeset when the page is idle: not in the way of the equations
    this.kernel = undefined;
    this.scene?.setChosenFrame(undefined);
    this.info.replaceChildren();
    const token = ++this.pending;
    idle(() => {
      if (token === this.pending) this.choose(this.select.value);
    });
  }

  /** The frame the view shows. */
  get frame(): string {
    return this.select.value;
  }

  /** The chosen frame's generated code (for the simulation's wrench), if it has some. */
  get kernelSpec(): FrameKernelSpec | undefined {
    return this.spec;
  }

  private choose(name: string): void {
    this.kernel = undefined;
    this.spec = undefined;
    this.typesetFor = '';
    this.message.textContent = '';
    // no readout of the frame chosen before, while this one's is typeset
    this.info.replaceChildren();
    if (!this.model) return;
    try {
      this.spec = frameSpec(this.model, name);
      this.kernel = instantiateFrameKernel(this.spec);
    } catch (e) {
      this.message.textContent =
        e instanceof RobotConfigError
          ? `No frame to show: ${e.errors[0]?.path}: ${e.errors[0]?.message}`
          : `No frame to show: ${(e as Error).message}`;
    }
    frameStats.frame = this.kernel ? name : undefined;
    this.update(true);
  }

  /** Click a link: its frame. */
  chooseLink(i: number): void {
    this.select.value = `link${i + 1}`;
    this.choose(this.select.value);
  }

  /** The arm moved: the frame's marker and ellipsoid now; with `text`, the typeset readout. */
  update(text: boolean): void {
    const k = this.kernel;
    if (!k) {
      this.scene?.setChosenFrame(undefined);
      this.info.replaceChildren();
      return;
    }
    const { R, pos, J } = k.at(this.host.q());
    const e = manipulabilityEllipsoid(J, k.n, k.joints.v);
    // the largest semi-axis drawn at a third of the arm's reach
    const reach = Math.max(1e-3, Math.hypot(pos[0]!, pos[1]!, pos[2]!));
    const scale = (0.3 * reach) / Math.max(1e-9, e.radii[0]!);
    this.scene?.setChosenFrame({ R, pos, ellipsoid: { ...e, scale } });
    frameStats.pos = Array.from(pos);
    if (this.scene) frameStats.handle = this.scene.screenPoint(Array.from(pos));
    if (!text) return;
    // typeset in idle time, the latest values only
    const first = this.typesetDue === undefined;
    this.typesetDue = { R: R.slice(), pos: pos.slice(), J: J.slice(), radii: e.radii };
    if (first)
      idle(() => {
        const d = this.typesetDue;
        this.typesetDue = undefined;
        if (d && this.kernel) this.typeset(d.R, d.pos, d.J, d.radii);
      });
  }

  private typeset(
    R: Float64Array,
    pos: Float64Array,
    J: Float64Array,
    radii: readonly number[],
  ): void {
    const n = this.kernel!.n;
    // 0 where it is zero to round-off; a small negative number not shown as −0.000
    const f = (x: number) => (Math.abs(x) < 5e-13 ? '0' : x.toFixed(3).replace(/^-(0\.0+)$/, '$1'));
    const T = [0, 1, 2].map((r) => [R[r * 3]!, R[r * 3 + 1]!, R[r * 3 + 2]!, pos[r]!].map(f));
    const Jrows = [0, 1, 2, 3, 4, 5].map((r) =>
      Array.from({ length: n }, (_, k) => f(J[r * n + k]!)),
    );
    const key = `${this.select.value}|${T.flat().join()}|${Jrows.flat().join()}`;
    if (key === this.typesetFor) return;
    this.typesetFor = key;
    const name = this.select.value.replace(/_/g, '\\_');
    const bmatrix = (rows: string[][]) =>
      `\\begin{bmatrix}${rows.map((r) => r.join(' & ')).join(' \\\\ ')}\\end{bmatrix}`;
    const pose = el('div', {
      class: 'math frame-pose',
      'aria-label': `T0F = ${JSON.stringify(T)}`,
    });
    renderMath(pose, `{}^{0}T_{\\text{${name}}} = ${bmatrix([...T, ['0', '0', '0', '1']])}`);
    const jac = el('div', {
      class: 'math frame-jacobian',
      'aria-label': `J = ${JSON.stringify(Jrows)}`,
    });
    renderMath(jac, `J = ${bmatrix(Jrows)}`);
    const yoshikawa = radii.reduce((a, x) => a * x, 1);
    const m = el('p', {
      class: 'muted frame-manipulability',
      text: `manipulability of the position Jacobian: singular values ${radii.map((x) => x.toPrecision(3)).join(', ')}; Yoshikawa's sqrt(det(J Jᵀ)) = ${yoshikawa.toPrecision(3)} (the green ellipsoid: the tool's speeds for |q̇| ≤ 1)`,
    });
    this.info.replaceChildren(pose, jac, m);
  }

  private pointerDown(e: PointerEvent): void {
    if (!this.scene || e.button !== 0) return;
    const hit = this.scene.pick(e.clientX, e.clientY);
    if (hit === undefined) return;
    if (hit !== 'handle') {
      this.chooseLink(hit);
      return;
    }
    if (!this.kernel) return;
    const why = this.host.noDrag?.();
    if (why) {
      this.message.textContent = why;
      return;
    }
    this.host.dragStart();
    this.dragging = { pointer: e.pointerId, depth: Array.from(this.kernel.at(this.host.q()).pos) };
    this.scene.orbit = false;
    try {
      (e.target as Element).setPointerCapture(e.pointerId);
    } catch {
      // a synthetic pointer (a test's) has nothing to capture
    }
    e.preventDefault();
  }

  private pointerMove(e: PointerEvent): void {
    const d = this.dragging;
    if (!d || e.pointerId !== d.pointer || !this.kernel || !this.scene) return;
    const target = this.scene.dragPoint(e.clientX, e.clientY, d.depth);
    if (!target) return;
    const t0 = performance.now();
    const { lower, upper } = this.host.limits();
    for (let k = 0; k < IK_ITERATIONS; k++)
      if (dlsStep(this.kernel, this.host.q(), target, lower, upper, IK_DAMPING) < 1e-5) break;
    frameStats.ikMs += performance.now() - t0;
    frameStats.drags++;
    frameStats.target = target;
    this.host.moved();
  }

  private pointerUp(e: PointerEvent): void {
    if (!this.dragging || e.pointerId !== this.dragging.pointer) return;
    this.dragging = undefined;
    if (this.scene) this.scene.orbit = true;
    this.host.moved(true);
  }
}
