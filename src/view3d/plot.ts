/** A small live line plot on a 2-D canvas: several series over a sliding time window. */
export class LinePlot {
  private readonly ctx: CanvasRenderingContext2D | null;
  private t: number[] = [];
  private series: number[][] = [];
  private dirty = false;

  constructor(
    readonly canvas: HTMLCanvasElement,
    private readonly title: string,
    private readonly window = 10,
  ) {
    this.ctx = canvas.getContext('2d');
  }

  clear(count: number): void {
    this.t = [];
    this.series = Array.from({ length: count }, () => []);
    this.dirty = true;
  }

  push(t: number, values: ArrayLike<number>): void {
    this.t.push(t);
    for (let i = 0; i < this.series.length; i++) this.series[i]!.push(values[i]!);
    // keep a bounded history
    if (this.t.length > 4000) {
      this.t.splice(0, 1000);
      for (const s of this.series) s.splice(0, 1000);
    }
    this.dirty = true;
  }

  draw(): void {
    const ctx = this.ctx;
    if (!ctx || !this.dirty) return;
    this.dirty = false;
    const { width: w, height: h } = this.canvas;
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = '#5b6470';
    ctx.font = '11px sans-serif';
    ctx.fillText(this.title, 6, 12);
    if (this.t.length < 2) return;
    const t1 = this.t[this.t.length - 1]!;
    const t0 = Math.max(this.t[0]!, t1 - this.window);
    let lo = Infinity;
    let hi = -Infinity;
    const first = this.t.findIndex((x) => x >= t0);
    for (const s of this.series) {
      for (let k = first; k < s.length; k++) {
        lo = Math.min(lo, s[k]!);
        hi = Math.max(hi, s[k]!);
      }
    }
    // a span of at least a millionth of the values: round-off in a conserved energy
    // (relative drift ~1e-13) draws as the flat line it is, not as magnified noise
    const span = Math.max(1e-9, 1e-6 * Math.max(Math.abs(lo), Math.abs(hi)));
    if (hi - lo < span) {
      const mid = (hi + lo) / 2;
      hi = mid + span / 2;
      lo = mid - span / 2;
    }
    const pad = 16;
    const x = (t: number) => pad + ((t - t0) / Math.max(1e-9, t1 - t0)) * (w - 2 * pad);
    const y = (v: number) => h - pad - ((v - lo) / (hi - lo)) * (h - 2 * pad);
    const colors = [
      '#1d4e89',
      '#e07a2e',
      '#2e9e6b',
      '#c0392b',
      '#8e44ad',
      '#7f8c8d',
      '#d4ac0d',
      '#16a085',
    ];
    // at most about one point per two pixels
    const stride = Math.max(1, Math.floor((this.t.length - first) / (w / 2)));
    this.series.forEach((s, i) => {
      ctx.strokeStyle = colors[i % colors.length]!;
      ctx.beginPath();
      ctx.moveTo(x(this.t[first]!), y(s[first]!));
      for (let k = first + stride; k < s.length; k += stride) ctx.lineTo(x(this.t[k]!), y(s[k]!));
      const last = s.length - 1;
      ctx.lineTo(x(this.t[last]!), y(s[last]!));
      ctx.stroke();
    });
    ctx.fillStyle = '#5b6470';
    ctx.fillText(hi.toPrecision(4), w - 70, 12);
    ctx.fillText(lo.toPrecision(4), w - 70, h - 4);
  }
}
