/**
 * The QR factorization of a tall system A x ≈ b taken one row at a time, keeping only
 * R (cols × cols), Qᵀb's first cols entries and the squared norm of the rest of Qᵀb (the
 * least-squares residual): memory independent of the number of rows. Rows are gathered in
 * blocks and each block is folded into R by Householder reflections on the stacked
 * [R; block] (Golub & Van Loan, Matrix Computations, 4th ed., §5.2.2 and §6.5.3, "updating
 * the QR factorization by rows"; the TSQR of Demmel et al. 2012 in its sequential form):
 * column k's reflector touches R's row k and the block only, as R is upper triangular, so a
 * block of r rows costs 4·r·(cols − k) flops at column k, the same as Householder QR of the
 * whole matrix, on data that stays in cache.
 */

export interface TriangularSystem {
  /** upper triangular, cols × cols, row-major */
  readonly R: Float64Array;
  /** the first cols entries of Qᵀ b */
  readonly z: Float64Array;
  /** |b − A x|² at the least-squares x: the squared norm of the rest of Qᵀ b */
  readonly residual: number;
}

const BLOCK_ROWS = 64;

export class StreamingQr {
  private readonly R: Float64Array;
  private readonly z: Float64Array;
  private residual = 0;
  private readonly block: Float64Array;
  private readonly rhs: Float64Array;
  private readonly dots: Float64Array;
  private rows = 0;

  constructor(readonly cols: number) {
    this.R = new Float64Array(cols * cols);
    this.z = new Float64Array(cols);
    this.block = new Float64Array(BLOCK_ROWS * cols);
    this.rhs = new Float64Array(BLOCK_ROWS);
    this.dots = new Float64Array(cols + 1);
  }

  /** Adds the row a (cols entries from `offset`, each times `weight`) with right-hand side b·weight. */
  add(a: ArrayLike<number>, offset: number, b: number, weight = 1): void {
    const c = this.cols;
    const o = this.rows * c;
    for (let j = 0; j < c; j++) this.block[o + j] = weight * a[offset + j]!;
    this.rhs[this.rows] = weight * b;
    if (++this.rows === BLOCK_ROWS) this.fold();
  }

  /** R, Qᵀb and the residual of the rows so far. */
  result(): TriangularSystem {
    this.fold();
    return { R: this.R.slice(), z: this.z.slice(), residual: this.residual };
  }

  /** [R; block] = Q [R'; 0]: R ← R', z ← (Qᵀ [z; rhs])₁..cols, the rest into the residual. */
  private fold(): void {
    const { cols: c, R, z, block, rhs, dots } = this;
    const r = this.rows;
    for (let k = 0; k < c; k++) {
      let s = 0;
      for (let i = 0; i < r; i++) s += block[i * c + k]! ** 2;
      if (s === 0) continue;
      // x = (R_kk, block[·][k]); v = x − α e₁ with α = −sign(x₀)|x|, H = I − 2 v vᵀ / vᵀv
      const x0 = R[k * c + k]!;
      const alpha = x0 >= 0 ? -Math.sqrt(x0 * x0 + s) : Math.sqrt(x0 * x0 + s);
      const v0 = x0 - alpha;
      const vv = v0 * v0 + s;
      // dots[j] = vᵀ column j (j ≥ k), dots[c] = vᵀ [z; rhs]
      for (let j = k; j < c; j++) dots[j] = v0 * R[k * c + j]!;
      dots[c] = v0 * z[k]!;
      for (let i = 0; i < r; i++) {
        const vi = block[i * c + k]!;
        if (vi === 0) continue;
        const o = i * c;
        for (let j = k; j < c; j++) dots[j] = dots[j]! + vi * block[o + j]!;
        dots[c] = dots[c]! + vi * rhs[i]!;
      }
      const f = 2 / vv;
      for (let j = k; j < c; j++) R[k * c + j] = R[k * c + j]! - f * dots[j]! * v0;
      z[k] = z[k]! - f * dots[c]! * v0;
      for (let i = 0; i < r; i++) {
        const vi = block[i * c + k]!;
        if (vi === 0) continue;
        const o = i * c;
        const g = f * vi;
        for (let j = k + 1; j < c; j++) block[o + j] = block[o + j]! - g * dots[j]!;
        block[o + k] = 0;
        rhs[i] = rhs[i]! - g * dots[c]!;
      }
      R[k * c + k] = alpha;
    }
    for (let i = 0; i < r; i++) this.residual += rhs[i]! ** 2;
    this.rows = 0;
  }
}
