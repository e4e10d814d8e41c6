/**
 * Compiles Polys into fast numeric code: one straight-line function that writes every
 * output from a dense vector of variable values (state-values.ts). The generated source
 * contains only numeric literals, `v[index]`, `*`, `+` and `o[k] =`: no user text is ever
 * part of it, so building it with the Function constructor evaluates nothing a user wrote.
 * Where the Function constructor is unavailable (a strict Content-Security-Policy), an
 * interpreter over the same flat arrays is used instead.
 */
import type { Poly } from '../cas/poly';

export type CompiledFn = (values: ArrayLike<number>, out: Float64Array) => void;

export interface CompiledPolys {
  readonly size: number;
  readonly fn: CompiledFn;
  /** Whether `fn` is generated code (true) or the interpreter (false). */
  readonly generated: boolean;
}

interface Flat {
  /** Per output: [termStart, termEnd) into coef/factorStart */
  outStart: Int32Array;
  coef: Float64Array;
  factorStart: Int32Array;
  factorVar: Int32Array;
  factorExp: Int32Array;
}

function flatten(polys: readonly Poly[]): Flat {
  const outStart: number[] = [0];
  const coef: number[] = [];
  const factorStart: number[] = [0];
  const factorVar: number[] = [];
  const factorExp: number[] = [];
  for (const p of polys) {
    for (const [m, c] of p.terms) {
      coef.push(c.toNumber());
      for (let k = 0; k < m.length; k++) {
        const x = m.charCodeAt(k);
        factorVar.push(x >> 4);
        factorExp.push(x & 15);
      }
      factorStart.push(factorVar.length);
    }
    outStart.push(coef.length);
  }
  return {
    outStart: Int32Array.from(outStart),
    coef: Float64Array.from(coef),
    factorStart: Int32Array.from(factorStart),
    factorVar: Int32Array.from(factorVar),
    factorExp: Int32Array.from(factorExp),
  };
}

function interpreter(f: Flat): CompiledFn {
  const { outStart, coef, factorStart, factorVar, factorExp } = f;
  return (v, o) => {
    for (let k = 0; k + 1 < outStart.length; k++) {
      let s = 0;
      for (let t = outStart[k]!; t < outStart[k + 1]!; t++) {
        let x = coef[t]!;
        for (let j = factorStart[t]!; j < factorStart[t + 1]!; j++) {
          const e = factorExp[j]!;
          const y = v[factorVar[j]!]!;
          x *= e === 1 ? y : e === 2 ? y * y : y ** e;
        }
        s += x;
      }
      o[k] = s;
    }
  };
}

function literal(x: number): string {
  const s = String(x);
  return x < 0 ? `(${s})` : s;
}

/** Terms per generated chunk: small enough for the JIT to optimize each function. */
const CHUNK_TERMS = 300;

/**
 * Source of a factory that returns the evaluator `(v, o) => void`. Each output is a sum
 * of chunk functions of at most CHUNK_TERMS terms (a single function of 10⁴ terms is never
 * optimized by the JIT: one such function ran 30 times slower); a chunk loads the
 * variables it uses and computes each power once.
 */
export function generateSource(polys: readonly Poly[]): string {
  const chunks: string[] = [];
  const outputs: string[] = [];
  polys.forEach((p, k) => {
    const entries = [...p.terms];
    const names: string[] = [];
    for (let start = 0; start < entries.length; start += CHUNK_TERMS) {
      const used = new Set<number>();
      const powers = new Map<string, string>();
      const factor = (index: number, e: number): string => {
        used.add(index);
        if (e === 1) return `x${index}`;
        const key = `${index}_${e}`;
        if (!powers.has(key))
          powers.set(key, `const p${key} = ${Array(e).fill(`x${index}`).join('*')};`);
        return `p${key}`;
      };
      const terms: string[] = [];
      for (const [m, c] of entries.slice(start, start + CHUNK_TERMS)) {
        const fs: string[] = [];
        for (let j = 0; j < m.length; j++) {
          const x = m.charCodeAt(j);
          fs.push(factor(x >> 4, x & 15));
        }
        const cn = c.toNumber();
        terms.push(
          fs.length === 0
            ? literal(cn)
            : cn === 1
              ? fs.join('*')
              : `${literal(cn)}*${fs.join('*')}`,
        );
      }
      const loads = [...used].sort((a, b) => a - b).map((i) => `const x${i} = v[${i}];`);
      const name = `c${chunks.length}`;
      chunks.push(
        `function ${name}(v) {\n${[...loads, ...powers.values()].join('\n')}\nreturn ${terms.join(' + ')};\n}`,
      );
      names.push(`${name}(v)`);
    }
    outputs.push(`o[${k}] = ${names.length ? names.join(' + ') : '0'};`);
  });
  return `'use strict';\n${chunks.join('\n')}\nreturn function evaluate(v, o) {\n${outputs.join('\n')}\n};`;
}

/** Builds the evaluator from generateSource's text (numbers and indices only). */
export function evaluatorFromSource(source: string): CompiledFn {
  // eslint-disable-next-line no-new-func
  return new Function(source)() as CompiledFn;
}

export function compilePolys(
  polys: readonly Poly[],
  options: { interpret?: boolean } = {},
): CompiledPolys {
  if (!options.interpret) {
    try {
      const fn = evaluatorFromSource(generateSource(polys));
      return { size: polys.length, fn, generated: true };
    } catch {
      // fall through to the interpreter
    }
  }
  return { size: polys.length, fn: interpreter(flatten(polys)), generated: false };
}
