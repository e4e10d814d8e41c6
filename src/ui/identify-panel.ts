/**
 * The Identify panel: the current robot's base parameters typeset (identification/, in a
 * worker of its own), a CSV log dropped or opened to fit them, the fitted values with their
 * deviations in a table, and measured against predicted τ per joint in a plot. "Synthetic
 * log" writes a CSV from an exciting trajectory with the robot's own numbers, to try it.
 */
import {
  browserWorkerFactory,
  DerivationClient,
  DerivationError,
  type IdentifyResult,
} from '../worker/client';
import { download, el } from './dom';
import { renderMath } from './katex-adapter';

const COLORS = ['#1f5fbf', '#c0392b', '#2e8b57', '#8e44ad', '#d68910', '#16a085', '#7f8c8d'];

export class IdentifyPanel {
  private readonly client = new DerivationClient(browserWorkerFactory());
  private robot: unknown;
  private robotName = '';
  /** the log dropped or opened, read by the worker as a stream (any size) */
  private log: Blob | undefined;
  private readonly details: HTMLDetailsElement;
  private readonly friction: HTMLInputElement;
  private readonly consistent: HTMLInputElement;
  private readonly status: HTMLElement;
  private readonly base: HTMLElement;
  private readonly fit: HTMLElement;
  private readonly trajectory: HTMLElement;
  private readonly file: HTMLInputElement;
  private shown = false;

  constructor(host: HTMLElement) {
    this.friction = el('input', { type: 'checkbox', id: 'identify-friction' });
    this.friction.addEventListener('change', () => void this.run());
    this.consistent = el('input', { type: 'checkbox', id: 'identify-consistent' });
    this.consistent.addEventListener('change', () => {
      if (this.log) void this.run();
    });
    this.file = el('input', {
      type: 'file',
      id: 'identify-file',
      accept: '.csv,text/csv',
      'aria-label': 'CSV log to fit',
    });
    this.file.hidden = true;
    this.file.addEventListener('change', () => {
      const f = this.file.files?.[0];
      if (f) void this.readFile(f);
    });
    const open = el('button', { type: 'button', id: 'identify-open', text: 'Fit a log (CSV)…' });
    open.addEventListener('click', () => this.file.click());
    const synth = el('button', {
      type: 'button',
      id: 'identify-synthetic',
      class: 'small',
      text: 'Download a synthetic log',
      title: 'an exciting trajectory with the robot’s own numbers, τ with noise 0.01',
    });
    synth.addEventListener('click', () => void this.synthetic());
    const design = el('button', {
      type: 'button',
      id: 'identify-design',
      class: 'small',
      text: 'Design a trajectory',
      title:
        'the Fourier series whose base regressor is best conditioned, at rest at its ends, within the joint limits (1 rad/s, 2 rad/s²): its log (CSV) and coefficients (JSON)',
    });
    design.addEventListener('click', () => void this.design());
    this.status = el('span', { class: 'muted', role: 'status' });
    this.base = el('div', { class: 'identify-base' });
    this.fit = el('div', { class: 'identify-fit' });
    this.trajectory = el('div', { class: 'identify-trajectory' });
    const drop = el(
      'div',
      { class: 'identify-drop', id: 'identify-drop' },
      'Drop a CSV log here (columns q1…qn, qd1…, qdd1…, tau1…, or t, q1…, tau1… as a robot records them; with a header), or ',
      open,
      ' ',
      synth,
      ' ',
      design,
      this.file,
    );
    drop.addEventListener('dragover', (e) => e.preventDefault());
    drop.addEventListener('drop', (e) => {
      e.preventDefault();
      const f = e.dataTransfer?.files[0];
      if (f) void this.readFile(f);
    });
    this.details = el(
      'details',
      { class: 'eq-section identify-panel', id: 'identify-panel' },
      el(
        'summary',
        {},
        el('span', { class: 'h', text: 'Identify: base parameters and a fit from measured data' }),
      ),
      el(
        'div',
        { class: 'code-controls' },
        el('label', { for: 'identify-friction' }, this.friction, ' friction parameters (Fv, Fc)'),
        el(
          'label',
          { for: 'identify-consistent' },
          this.consistent,
          ' physically consistent fit (every link a body that can exist)',
        ),
        this.status,
      ),
      this.base,
      drop,
      this.trajectory,
      this.fit,
    );
    this.details.addEventListener('toggle', () => {
      if (this.details.open && !this.shown) void this.run();
    });
    host.replaceChildren(this.details);
  }

  setRobot(robot: unknown, name: string): void {
    this.robot = robot;
    this.robotName = name;
    this.log = undefined;
    this.shown = false;
    delete this.details.dataset.identified;
    delete this.details.dataset.fitted;
    delete this.details.dataset.consistent;
    delete this.details.dataset.designed;
    this.trajectory.replaceChildren();
    this.fit.replaceChildren();
    if (this.details.open) void this.run();
    else this.base.replaceChildren();
  }

  clear(message: string): void {
    this.robot = undefined;
    this.shown = false;
    this.status.textContent = message;
    this.base.replaceChildren();
    this.fit.replaceChildren();
  }

  private async readFile(f: File): Promise<void> {
    this.log = f;
    await this.run();
  }

  /** `call` in the worker; a failure becomes the status line, cancellation nothing. */
  private async request<T>(
    what: string,
    call: (robot: unknown) => Promise<T>,
  ): Promise<T | undefined> {
    if (this.robot === undefined) return undefined;
    try {
      return await call(this.robot);
    } catch (e) {
      if (e instanceof DerivationError && e.data.code === 'cancelled') return undefined;
      this.status.textContent = `Cannot ${what}: ${(e as Error).message}`;
      return undefined;
    }
  }

  private async run(): Promise<void> {
    this.status.textContent = this.log
      ? 'Reading and fitting the log…'
      : 'Finding the base parameters…';
    this.shown = true;
    const options = {
      friction: this.friction.checked,
      ...(this.log !== undefined ? { log: this.log, consistent: this.consistent.checked } : {}),
    };
    const r = await this.request('identify', (robot) => this.client.identify(robot, options));
    if (!r) {
      this.fit.replaceChildren();
      return;
    }
    const rep = r.report;
    this.status.textContent = `${rep.base.length} base parameters of ${rep.standard.length} (numerical rank ${rep.rank}); ${r.ms.toFixed(0)} ms`;
    const list = el('div', { class: 'compact-lines' });
    for (const b of rep.base) {
      const m = el('div', { class: 'identify-param', 'data-name': b.name });
      renderMath(m, `${b.latex} = ${b.expression.latex}`);
      list.append(m);
    }
    const notes = rep.notes.map((n) => el('p', { class: 'muted', text: n }));
    this.base.replaceChildren(
      el('p', {
        class: 'muted',
        text: "τ = Y_b(q, q̇, q̈) β. Standard parameters per link, in Khalil's (modified DH) frames: XX…ZZ the tensor about the frame's origin, MX MY MZ = m·r, M the mass, Ia the actuator, Fv Fc friction; suffix R: grouped.",
      }),
      list,
      ...notes,
    );
    this.details.dataset.identified = String(rep.base.length);
    if (r.fit) this.showFit(r);
  }

  private showFit(r: IdentifyResult): void {
    const f = r.fit!;
    const own = r.report.base.map((b) => b.value);
    const g = (x: number) => Number(x.toPrecision(6)).toString();
    const table = el('table', { class: 'code-counts identify-table' });
    table.append(
      el(
        'tr',
        {},
        ...['parameter', 'fitted', 'sd', 'sd %', 'robot file'].map((h) =>
          el('th', { scope: 'col', text: h }),
        ),
      ),
    );
    f.params.forEach((p, k) =>
      table.append(
        el(
          'tr',
          { 'data-name': p.name },
          el('th', { scope: 'row', text: p.name }),
          el('td', { text: g(p.value) }),
          el('td', { text: g(p.sd) }),
          el('td', { text: Number.isFinite(p.relativeSd) ? p.relativeSd.toFixed(2) : '∞' }),
          el('td', { text: own[k] === null ? '–' : g(own[k]!) }),
        ),
      ),
    );
    const p = f.log.processed;
    const read = p
      ? `${f.log.rows} rows of t, q, τ at ${g(p.rate)} Hz: q and τ low-passed alike (zero-phase Butterworth, ${g(p.cutoff)} Hz), q̇ and q̈ by central differences, ${p.decimate === 1 ? 'every sample' : `1 sample in ${p.decimate}`} kept. `
      : '';
    const summary = el('p', {
      class: 'muted',
      id: 'identify-summary',
      text: `${read}${f.samples} samples, weighted least squares; condition number ${g(f.condition)}; residual RMS per joint ${f.rms.map(g).join(', ')}.`,
    });
    const notes = f.notes.map((text) =>
      el('p', { class: 'form-warnings fit-note', role: 'status', text }),
    );
    const canvas = el('canvas', { class: 'identify-plot', id: 'identify-plot' });
    this.fit.replaceChildren(summary, ...notes, canvas, table, ...this.physical(r));
    drawFit(canvas, f.measured, f.predicted);
    this.details.dataset.fitted = String(f.params.length);
  }

  /** With the consistent fit: each link's mass and principal moments, and the URDF. */
  private physical(r: IdentifyResult): HTMLElement[] {
    const ph = r.fit?.physical;
    if (!ph) {
      delete this.details.dataset.consistent;
      return [];
    }
    const g = (x: number) => Number(x.toPrecision(4)).toString();
    const table = el('table', { class: 'code-counts identify-physical', id: 'identify-physical' });
    table.append(
      el(
        'tr',
        {},
        ...['link', 'fit', 'mass', 'centre of mass', 'principal moments', 'J > 0'].map((h) =>
          el('th', { scope: 'col', text: h }),
        ),
      ),
    );
    const rows: [string, readonly (typeof ph.consistent)[number][] | undefined][] = [
      ['least squares', ph.leastSquares],
      ['consistent', ph.consistent],
      ['robot file', ph.file],
    ];
    ph.consistent.forEach((_, j) => {
      for (const [what, links] of rows) {
        const l = links?.[j];
        if (!l) continue;
        table.append(
          el(
            'tr',
            { 'data-link': String(j + 1), 'data-fit': what },
            el('th', { scope: 'row', text: String(j + 1) }),
            el('td', { text: what }),
            el('td', { text: g(l.mass) }),
            el('td', { text: l.com.map(g).join(', ') }),
            el('td', { text: l.principal.map(g).join(', ') }),
            el('td', { text: l.consistent ? 'yes' : 'no' }),
          ),
        );
      }
    });
    const urdf = el('button', {
      type: 'button',
      class: 'small',
      id: 'identify-urdf',
      text: 'Download the identified URDF',
    });
    urdf.addEventListener('click', () =>
      download(
        `${this.robotName || 'robot'}-identified.urdf`.replace(/[^\w.-]+/g, '_'),
        ph.urdf,
        'application/xml',
      ),
    );
    this.details.dataset.consistent = String(ph.consistent.every((l) => l.consistent));
    return [
      el('p', {
        class: 'muted',
        text: `Physically consistent fit: every link's pseudo-inertia J positive definite (log-Cholesky, Levenberg-Marquardt), pulled a little toward the robot file's values; residual RMS per joint ${ph.rms.map(g).join(', ')}. Mass, centre of mass and principal moments in each link's identification frame.`,
      }),
      table,
      urdf,
    ];
  }

  private async design(): Promise<void> {
    this.status.textContent = 'Designing an exciting trajectory…';
    const r = await this.request('design a trajectory', (robot) =>
      this.client.excite(robot, 2000, 0.01, true),
    );
    if (!r?.design) return;
    const d = r.design;
    const g = (x: number) => Number(x.toPrecision(4)).toString();
    this.status.textContent = `Trajectory designed in ${(d.ms / 1000).toFixed(1)} s: condition number ${g(d.fixed.condition)} (the fixed series) → ${g(d.condition)}; log det(WᵀW/N) ${d.fixed.logDet.toFixed(1)} → ${d.logDet.toFixed(1)}. Its log and coefficients are downloaded; drop the log here to fit it.`;
    this.details.dataset.designed = g(d.condition);
    // the designed q(t), one band per joint, from the log's q columns
    const lines = r.csv.trim().split('\n');
    const head = lines[0]!.split(',');
    const qCols = head.flatMap((h, k) => (/^q\d+$/.test(h) ? [k] : []));
    const rows = lines.slice(1).map((l) => {
      const v = l.split(',');
      return qCols.map((k) => Number(v[k]));
    });
    const canvas = el('canvas', { class: 'identify-plot', id: 'identify-trajectory' });
    this.trajectory.replaceChildren(
      el('p', {
        class: 'muted',
        text: `The designed trajectory: q₁ … q${qCols.length} over ${rows.length} samples (each band scaled to its joint's range).`,
      }),
      canvas,
    );
    drawBands(canvas, [{ rows, width: 1.5 }], (i) => `q${i + 1}`);
    const base = `${this.robotName || 'robot'}-designed`.replace(/[^\w.-]+/g, '_');
    download(`${base}-log.csv`, r.csv, 'text/csv');
    download(`${base}-coefficients.json`, d.coefficients, 'application/json');
  }

  private async synthetic(): Promise<void> {
    this.status.textContent = 'Writing a synthetic log…';
    const r = await this.request('write the log', (robot) => this.client.excite(robot, 2000, 0.01));
    if (!r) return;
    this.status.textContent = 'Synthetic log written: drop it here to fit it.';
    download(`${this.robotName || 'robot'}-log.csv`.replace(/[^\w.-]+/g, '_'), r.csv, 'text/csv');
  }
}

/** Measured (thin, light) and predicted (dark) τ per joint, one band per joint. */
function drawFit(
  canvas: HTMLCanvasElement,
  measured: readonly (readonly number[])[],
  predicted: readonly (readonly number[])[],
): void {
  drawBands(
    canvas,
    [
      { rows: measured, alpha: 0.35, width: 2.5 },
      { rows: predicted, color: '#222', width: 1 },
    ],
    (i) => `τ${i + 1}`,
  );
}

/** Rows of values (one per joint) drawn as one band per joint, each scaled to the first series. */
function drawBands(
  canvas: HTMLCanvasElement,
  series: readonly {
    rows: readonly (readonly number[])[];
    /** default: the joint's colour */
    color?: string;
    alpha?: number;
    width: number;
  }[],
  label: (joint: number) => string,
): void {
  const first = series[0]!.rows;
  const n = first[0]?.length ?? 0;
  const width = canvas.parentElement?.clientWidth || 640;
  const band = 90;
  const dpr = globalThis.devicePixelRatio || 1;
  canvas.style.width = `${width}px`;
  canvas.style.height = `${band * n}px`;
  canvas.width = Math.round(width * dpr);
  canvas.height = Math.round(band * n * dpr);
  const ctx = canvas.getContext('2d');
  if (!ctx || n === 0) return;
  ctx.scale(dpr, dpr);
  ctx.font = '11px system-ui, sans-serif';
  for (let i = 0; i < n; i++) {
    let lo = Infinity;
    let hi = -Infinity;
    for (const m of first) {
      lo = Math.min(lo, m[i]!);
      hi = Math.max(hi, m[i]!);
    }
    const span = hi - lo || 1;
    const y0 = i * band;
    const X = (k: number) => 40 + ((width - 50) * k) / Math.max(1, first.length - 1);
    const Y = (v: number) => y0 + band - 8 - ((band - 16) * (v - lo)) / span;
    for (const s of series) {
      ctx.strokeStyle = s.color ?? COLORS[i % COLORS.length]!;
      ctx.globalAlpha = s.alpha ?? 1;
      ctx.lineWidth = s.width;
      ctx.beginPath();
      s.rows.forEach((d, k) => (k === 0 ? ctx.moveTo(X(k), Y(d[i]!)) : ctx.lineTo(X(k), Y(d[i]!))));
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
    ctx.fillStyle = '#333';
    ctx.fillText(label(i), 4, y0 + band / 2);
  }
}
