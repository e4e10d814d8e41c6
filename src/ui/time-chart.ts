/**
 * The page's one adapter to its plotting library, uPlot (https://github.com/leeoniya/uPlot,
 * MIT): charts of values over time with axes, units, a legend and zoom.
 *
 * Why uPlot: about 50 KB minified and no dependencies; it draws on one 2-D canvas and
 * redraws tens of thousands of points in a millisecond or two, which the live simulation
 * plots need at 60 frames/s beside a WebGL view; it has the axes, ticks, legend with the
 * values under the cursor, drag-to-zoom (double-click to reset) and cursor sync between
 * charts that the identification plots need; and it is kept (regular releases, its own
 * TypeScript types). Chart.js (about 200 KB) and Plotly (megabytes) are larger and slower
 * on dense series; the hand-drawn canvases the page had have no axes, units or legend.
 *
 * Nothing else in the page imports uPlot: a chart is a `TimeChart` (data set once, zoomable)
 * or a `LiveTimeChart` (samples pushed, the last seconds shown).
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { firstAtOrAfter, tickLabels, valueRange } from './chart-range';
import { el } from './dom';

/** The most lines a chart's legend lists. */
export const MAX_LEGEND_LINES = 24;

export interface ChartLine {
  /** the legend's label */
  readonly label: string;
  readonly color: string;
  /** CSS pixels; default 1.25 */
  readonly width?: number;
  /** 0…1; default 1 */
  readonly alpha?: number;
  readonly dash?: readonly number[];
}

export interface ChartOptions {
  /** the value axis' label with its unit, e.g. "τ₁ (N·m)" */
  readonly yLabel: string;
  /** default "t (s)" */
  readonly xLabel?: string;
  readonly lines: readonly ChartLine[];
  /** CSS pixels of the plotting area and axes (the legend is below); default 140 */
  readonly height?: number;
  /** the chart's root element's id (tests) */
  readonly id?: string;
  /** charts of one group move their cursors and zoom together */
  readonly group?: ChartGroup;
  /** the value axis spans at least this fraction of the values (see valueRange) */
  readonly minRelativeSpan?: number;
}

/** Charts sharing a time axis: the cursor and the zoom of one move the others. */
export class ChartGroup {
  private static next = 0;
  readonly key = `dynagen-chart-${ChartGroup.next++}`;
  private readonly members = new Set<uPlot>();
  private syncing = false;

  add(u: uPlot): void {
    this.members.add(u);
  }

  remove(u: uPlot): void {
    this.members.delete(u);
  }

  /** One member's x scale changed (a zoom, or its reset): the others follow. */
  zoomed(from: uPlot): void {
    if (this.syncing) return;
    const { min, max } = from.scales.x!;
    if (min === undefined || max === undefined) return;
    this.syncing = true;
    try {
      for (const u of this.members) if (u !== from) u.setScale('x', { min, max });
    } finally {
      this.syncing = false;
    }
  }
}

const FALLBACK_WIDTH = 420;

/** A chart whose data is set as a whole: zoom by dragging, double-click to see it all. */
export class TimeChart {
  readonly root: HTMLElement;
  private readonly plot: uPlot;
  private readonly resize: ResizeObserver | undefined;

  constructor(
    host: HTMLElement,
    private readonly options: ChartOptions,
  ) {
    // the axes are drawn on the canvas: their labels are said here for readers and tests
    this.root = el('div', {
      class: 'time-chart',
      role: 'figure',
      'aria-label': `${options.yLabel} against ${options.xLabel ?? 't (s)'}`,
      ...(options.id ? { id: options.id } : {}),
    });
    host.append(this.root);
    const o = options;
    const group = o.group;
    const minRel = o.minRelativeSpan ?? 1e-6;
    const opts: uPlot.Options = {
      width: this.width(),
      height: o.height ?? 140,
      scales: {
        x: { time: false },
        y: { range: (_u, lo, hi) => valueRange(lo, hi, minRel) },
      },
      axes: [
        { label: o.xLabel ?? 't (s)', stroke: '#5b6470', size: 34, labelSize: 16 },
        {
          label: o.yLabel,
          stroke: '#5b6470',
          size: 60,
          labelSize: 16,
          values: (_u, ticks) => tickLabels(ticks),
        },
      ],
      series: [
        { label: o.xLabel ?? 't (s)' },
        ...o.lines.map((l): uPlot.Series => ({
          label: l.label,
          stroke: l.color,
          width: l.width ?? 1.25,
          alpha: l.alpha ?? 1,
          ...(l.dash ? { dash: [...l.dash] } : {}),
          points: { show: false },
        })),
      ],
      cursor: {
        drag: { x: true, y: false },
        ...(group ? { sync: { key: group.key } } : {}),
      },
      // a legend row per line up to a point: a 101-joint robot's would be a wall under the
      // chart (its lines keep their joints' colours, and the aria-label names them all)
      legend: { show: o.lines.length <= MAX_LEGEND_LINES, live: true },
      hooks: {
        setScale: [
          (u, key) => {
            if (key !== 'x') return;
            // the time range shown, for tests (a zoom changes it)
            const { min, max } = u.scales.x!;
            this.root.dataset.xRange = `${min},${max}`;
            group?.zoomed(u);
          },
        ],
      },
    };
    this.plot = new uPlot(opts, [[], ...o.lines.map(() => [])], this.root);
    group?.add(this.plot);
    // the page's layout decides the width; a collapsed section has none yet
    if (typeof ResizeObserver !== 'undefined') {
      this.resize = new ResizeObserver(() => {
        const width = this.width();
        if (Math.abs(width - this.plot.width) > 1)
          this.plot.setSize({ width, height: this.plot.height });
      });
      this.resize.observe(host);
    }
  }

  /** The times and one array of values per line; the axes fit the data (the zoom resets). */
  set(t: ArrayLike<number>, values: readonly ArrayLike<number>[]): void {
    this.plot.setData([t as number[], ...(values as number[][])], true);
  }

  /** The canvas the lines are drawn on (tests read its pixels). */
  get canvas(): HTMLCanvasElement {
    return this.plot.ctx.canvas;
  }

  destroy(): void {
    this.resize?.disconnect();
    this.options.group?.remove(this.plot);
    this.plot.destroy();
    this.root.remove();
  }

  private width(): number {
    const w = this.root.parentElement?.clientWidth ?? 0;
    return Math.max(200, Math.floor(w > 0 ? w : FALLBACK_WIDTH));
  }
}

/**
 * A live chart: samples are pushed as the simulation makes them, and `draw` shows the last
 * `window` seconds, at most one point per CSS pixel column per line. History is bounded.
 */
export class LiveTimeChart {
  private chart: TimeChart | undefined;
  private t: number[] = [];
  private series: number[][] = [];
  private dirty = false;

  constructor(
    private readonly host: HTMLElement,
    private readonly window = 10,
    private readonly maxSamples = 4000,
  ) {}

  /** A new run: its lines (and so the legend) and the value axis' label. */
  reset(options: ChartOptions): void {
    this.chart?.destroy();
    this.chart = new TimeChart(this.host, options);
    this.t = [];
    this.series = options.lines.map(() => []);
    this.dirty = true;
  }

  push(t: number, values: ArrayLike<number>): void {
    this.t.push(t);
    for (let i = 0; i < this.series.length; i++) this.series[i]!.push(values[i]!);
    if (this.t.length > this.maxSamples) {
      const drop = this.maxSamples >> 2;
      this.t.splice(0, drop);
      for (const s of this.series) s.splice(0, drop);
    }
    this.dirty = true;
  }

  /** Redraws if samples came since the last draw (a paused chart keeps its zoom). */
  draw(): void {
    if (!this.chart || !this.dirty) return;
    this.dirty = false;
    const n = this.t.length;
    if (n === 0) return this.chart.set([], this.series);
    const first = firstAtOrAfter(this.t, this.t[n - 1]! - this.window);
    // about one point per pixel column: more is not seen, and costs time every frame
    const columns = Math.max(100, this.chart.canvas.clientWidth);
    const stride = Math.max(1, Math.floor((n - first) / columns));
    const pick = (xs: readonly number[]) => {
      const out: number[] = [];
      for (let k = first; k < n; k += stride) out.push(xs[k]!);
      if ((n - 1 - first) % stride !== 0) out.push(xs[n - 1]!);
      return out;
    };
    this.chart.set(pick(this.t), this.series.map(pick));
  }

  get canvas(): HTMLCanvasElement | undefined {
    return this.chart?.canvas;
  }
}
