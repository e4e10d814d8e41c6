/**
 * The Identify panel: the current robot's base parameters typeset (identification/, in a
 * worker of its own), a CSV log dropped or opened to fit them, the fitted values with their
 * deviations in a table, and measured against predicted τ per joint in a chart each
 * (time-chart.ts, zoomed together). "Synthetic log" writes a CSV from an exciting trajectory
 * with the robot's own numbers, to try it; "Design a trajectory" plots and downloads the
 * designed one; the consistent fit gives each link's body and the identified URDF; a second
 * log of the robot holding a load gives the payload's mass, centre of mass and inertia.
 */
import {
  browserWorkerFactory,
  DerivationClient,
  DerivationError,
  type IdentifyResult,
} from '../worker/client';
import { axisLabel, forceUnit, jointColor, positionUnit } from './chart-range';
import { download, el } from './dom';
import { renderMath } from './katex-adapter';
import { ChartGroup, TimeChart } from './time-chart';

export class IdentifyPanel {
  private readonly client = new DerivationClient(browserWorkerFactory());
  private robot: unknown;
  private robotName = '';
  /** the log dropped or opened, read by the worker as a stream (any size) */
  private log: Blob | undefined;
  /** a second log, the robot holding a payload: its inertials are identified */
  private payloadLog: Blob | undefined;
  private readonly payloadButton: HTMLButtonElement;
  private readonly details: HTMLDetailsElement;
  private readonly friction: HTMLInputElement;
  private readonly consistent: HTMLInputElement;
  private readonly status: HTMLElement;
  private readonly base: HTMLElement;
  private readonly fit: HTMLElement;
  private readonly trajectory: HTMLElement;
  private readonly file: HTMLInputElement;
  private shown = false;
  /** the charts drawn now, destroyed before new ones (each observes its host's size) */
  private fitCharts: TimeChart[] = [];
  private trajectoryCharts: TimeChart[] = [];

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
    const payloadFile = el('input', {
      type: 'file',
      id: 'identify-payload-file',
      accept: '.csv,text/csv',
      'aria-label': 'CSV log of the robot holding a payload',
    });
    payloadFile.hidden = true;
    payloadFile.addEventListener('change', () => {
      const f = payloadFile.files?.[0];
      if (!f) return;
      this.payloadLog = f;
      void this.run();
    });
    this.payloadButton = el('button', {
      type: 'button',
      id: 'identify-payload',
      class: 'small',
      text: 'Payload: a log with the load…',
      title:
        'a second log, the same robot holding a load rigidly on its last link: the load’s mass, centre of mass and inertia, from both logs',
    });
    this.payloadButton.disabled = true;
    this.payloadButton.addEventListener('click', () => payloadFile.click());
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
      ' ',
      this.payloadButton,
      this.file,
      payloadFile,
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
    this.setLog(undefined);
    this.shown = false;
    delete this.details.dataset.identified;
    delete this.details.dataset.fitted;
    delete this.details.dataset.consistent;
    delete this.details.dataset.designed;
    delete this.details.dataset.payload;
    this.clearCharts();
    this.trajectory.replaceChildren();
    this.fit.replaceChildren();
    if (this.details.open) void this.run();
    else this.base.replaceChildren();
  }

  clear(message: string): void {
    this.robot = undefined;
    this.shown = false;
    this.status.textContent = message;
    this.clearCharts();
    this.base.replaceChildren();
    this.fit.replaceChildren();
  }

  private clearCharts(): void {
    for (const c of [...this.fitCharts, ...this.trajectoryCharts]) c.destroy();
    this.fitCharts = [];
    this.trajectoryCharts = [];
  }

  /** A new log: a payload log belonged to the previous experiment. */
  private setLog(log: Blob | undefined): void {
    this.log = log;
    this.payloadLog = undefined;
    this.payloadButton.disabled = log === undefined;
  }

  private async readFile(f: File): Promise<void> {
    this.setLog(f);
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
      ...(this.log !== undefined && this.payloadLog !== undefined
        ? { payloadLog: this.payloadLog }
        : {}),
    };
    const r = await this.request('identify', (robot) => this.client.identify(robot, options));
    if (!r) {
      for (const c of this.fitCharts) c.destroy();
      this.fitCharts = [];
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
    const plots = el('div', { class: 'identify-plot', id: 'identify-plot' });
    for (const c of this.fitCharts) c.destroy();
    this.fit.replaceChildren(
      summary,
      ...notes,
      plots,
      table,
      ...this.physical(r),
      ...this.payload(r),
    );
    this.fitCharts = fitCharts(plots, f);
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

  /** With a payload log: the load's mass, centre of mass and inertia in the last link's frame. */
  private payload(r: IdentifyResult): HTMLElement[] {
    const p = r.fit?.payload;
    if (!p) {
      delete this.details.dataset.payload;
      return [];
    }
    const g = (x: number) => Number(x.toPrecision(6)).toString();
    const n = r.fit!.joints.length;
    const table = el('table', {
      class: 'code-counts identify-payload',
      id: 'identify-payload-table',
    });
    const row = (name: string, ...cells: string[]) =>
      el(
        'tr',
        {},
        el('th', { scope: 'row', text: name }),
        ...cells.map((text) => el('td', { text })),
      );
    table.append(
      row('mass (kg)', g(p.mass)),
      row('centre of mass (m)', ...p.com.map(g)),
      ...p.inertia.map((r, a) => row(a === 0 ? 'inertia about it (kg·m²)' : '', ...r.map(g))),
    );
    this.details.dataset.payload = g(p.mass);
    return [
      el('p', {
        class: 'muted',
        text: `The payload held by link ${n}, from both logs (${p.samples[0]} samples without it, ${p.samples[1]} with it), in link ${n}'s frame:`,
      }),
      table,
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
    // the designed q(t), from the log's t and q columns
    const lines = r.csv.trim().split('\n');
    const head = lines[0]!.split(',');
    const tCol = head.indexOf('t');
    const qCols = head.flatMap((h, k) => (/^q\d+$/.test(h) ? [k] : []));
    const t: number[] = [];
    const q: number[][] = qCols.map(() => []);
    for (const line of lines.slice(1)) {
      const v = line.split(',');
      t.push(Number(v[tCol]));
      qCols.forEach((k, i) => q[i]!.push(Number(v[k])));
    }
    const plots = el('div', { class: 'identify-plot', id: 'identify-trajectory' });
    for (const c of this.trajectoryCharts) c.destroy();
    this.trajectory.replaceChildren(
      el('p', {
        class: 'muted',
        text: `The designed trajectory: q₁ … q${qCols.length} over ${g(t[t.length - 1] ?? 0)} s, ${t.length} samples. Drag across a plot to zoom in, double-click to zoom out.`,
      }),
      plots,
    );
    const units = d.joints.map(positionUnit);
    const chart = new TimeChart(plots, {
      yLabel: axisLabel('q', units),
      height: 220,
      lines: qCols.map((_, i) => ({
        label: `q${i + 1} (${units[i] ?? 'rad'})`,
        color: jointColor(i),
        width: 1.5,
      })),
    });
    chart.set(t, q);
    this.trajectoryCharts = [chart];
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

/**
 * Measured τ (wide, light) and predicted τ (thin) per joint, one chart each in the joint's
 * colour, against time (or the sample's number when the log has no t), zoomed together.
 */
function fitCharts(host: HTMLElement, f: NonNullable<IdentifyResult['fit']>): TimeChart[] {
  const group = new ChartGroup();
  const x = f.time ?? f.measured.map((_, k) => k);
  return f.joints.map((type, i) => {
    const unit = forceUnit(type);
    const chart = new TimeChart(host, {
      yLabel: `τ${i + 1} (${unit})`,
      xLabel: f.time ? 't (s)' : 'sample',
      height: 120,
      group,
      lines: [
        { label: `measured τ${i + 1} (${unit})`, color: jointColor(i), width: 3, alpha: 0.35 },
        { label: `predicted τ${i + 1} (${unit})`, color: jointColor(i), width: 1.25 },
      ],
    });
    chart.set(x, [f.measured.map((m) => m[i]!), f.predicted.map((p) => p[i]!)]);
    return chart;
  });
}
