/**
 * Compiles Polys into fast numeric code: one straight-line function that writes every
 * output from a dense vector of variable values (state-values.ts). The generated source
 * contains only numeric literals, `v[index]`, `*`, `+` and `o[k] =`: no user text is ever
 * part of it, so building it with the Function constructor evaluates nothing a user wrote.
 * Where the Function constructor is unavailable (a strict Content-Security-Policy), an
 * interpreter over the same flat arrays is used instead.
 */
import type { Monomial } from '../cas/monomial';
import type { Poly } from '../cas/poly';
import type { Coef } from '../cas/rational';

export type CompiledFn = (values: ArrayLike<number>, out: Float64Array) => void;

/** Groups of outputs, each compiled to its own evaluator writing `o[0…]` of that group. */
export type PolyGroups = readonly (readonly Poly[])[];

export interface CompiledPolys {
  /** One evaluator per group, in order. */
  readonly fns: readonly CompiledFn[];
  /** Whether `fns` are generated code (true) or the interpreter (false). */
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

/** Source of one chunk function: loads the variables it uses, computes each power once. */
function chunkSource(name: string, entries: readonly (readonly [Monomial, Coef])[]): string {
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
  for (const [m, c] of entries) {
    const fs: string[] = [];
    for (let j = 0; j < m.length; j++) {
      const x = m.charCodeAt(j);
      fs.push(factor(x >> 4, x & 15));
    }
    const cn = c.toNumber();
    terms.push(
      fs.length === 0 ? literal(cn) : cn === 1 ? fs.join('*') : `${literal(cn)}*${fs.join('*')}`,
    );
  }
  const loads = [...used].sort((a, b) => a - b).map((i) => `const x${i} = v[${i}];`);
  return `function ${name}(v) {\n${[...loads, ...powers.values()].join('\n')}\nreturn ${terms.join(' + ')};\n}`;
}

/**
 * Source of a factory that returns one evaluator `(v, o) => void` per group. Each output
 * is a sum of chunk functions of at most CHUNK_TERMS terms (a single function of 10⁴ terms
 * is never optimized by the JIT: one such function ran 30 times slower). A Poly that
 * appears in several groups (the same object) shares its chunks.
 */
export function generateSource(groups: PolyGroups): string {
  const chunks: string[] = [];
  const sums = new Map<Poly, string>();
  const sum = (p: Poly): string => {
    const known = sums.get(p);
    if (known !== undefined) return known;
    const entries = [...p.terms];
    const names: string[] = [];
    for (let start = 0; start < entries.length; start += CHUNK_TERMS) {
      const name = `c${chunks.length}`;
      chunks.push(chunkSource(name, entries.slice(start, start + CHUNK_TERMS)));
      names.push(`${name}(v)`);
    }
    const s = names.length ? names.join(' + ') : '0';
    sums.set(p, s);
    return s;
  };
  const evaluators = groups.map(
    (polys) => `function (v, o) {\n${polys.map((p, k) => `o[${k}] = ${sum(p)};`).join('\n')}\n}`,
  );
  return `'use strict';\n${chunks.join('\n')}\nreturn [\n${evaluators.join(',\n')}\n];`;
}

/** Builds the evaluators from generateSource's text (numbers and indices only). */
export function evaluatorsFromSource(source: string): CompiledFn[] {
  // eslint-disable-next-line no-new-func
  return new Function(source)() as CompiledFn[];
}

export function compilePolys(
  groups: PolyGroups,
  options: { interpret?: boolean } = {},
): CompiledPolys {
  if (!options.interpret) {
    try {
      return { fns: evaluatorsFromSource(generateSource(groups)), generated: true };
    } catch {
      // fall through to the interpreter
    }
  }
  return { fns: groups.map((polys) => interpreter(flatten(polys))), generated: false };
}
