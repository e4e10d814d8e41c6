/**
 * How variables are written: plain text (what users copy, and what nerdamer re-reads in
 * the tests) and LaTeX. Joint sines and cosines take the textbook short forms S1, C1
 * (S_{1}, C_{1}) unless a robot parameter already uses such a name, in which case they are
 * written sin(q1), cos(q1).
 */
import { varInfo } from './variables';
import type { Poly } from './poly';

export interface NameStyle {
  /** `short`: S1, C1. `long`: sin(q1), cos(q1). */
  readonly trig: 'short' | 'long';
  /**
   * Measured (floating) numbers in full round-trip precision rather than the printed
   * 12 digits: for names that must tell two numbers apart (a variable cos(q1 + 0.11)).
   */
  readonly fullPrecision?: boolean;
}

export const DEFAULT_STYLE: NameStyle = { trig: 'short' };

const GREEK = new Set([
  'alpha',
  'beta',
  'gamma',
  'delta',
  'epsilon',
  'zeta',
  'eta',
  'theta',
  'iota',
  'kappa',
  'lambda',
  'mu',
  'nu',
  'xi',
  'rho',
  'sigma',
  'tau',
  'phi',
  'chi',
  'psi',
  'omega',
  'Gamma',
  'Delta',
  'Theta',
  'Lambda',
  'Xi',
  'Sigma',
  'Phi',
  'Psi',
  'Omega',
]);

/** LaTeX for a parameter symbol: m1 → m_{1}, Ixx2 → I_{xx2}, alpha3 → \alpha_{3}, D_2 → D_{2}. */
export function symbolLatex(name: string): string {
  const us = name.indexOf('_');
  if (us > 0)
    return `${baseLatex(name.slice(0, us))}_{${escapeText(name.slice(us + 1).replace(/_/g, ','))}}`;
  const greek = /^([A-Za-z]+?)(\d*)$/.exec(name);
  if (greek && GREEK.has(greek[1]!)) return `\\${greek[1]}${greek[2] ? `_{${greek[2]}}` : ''}`;
  const m = /^([A-Za-z])([A-Za-z]{0,3}\d*)$/.exec(name);
  if (m) return m[2] ? `${m[1]}_{${m[2]}}` : m[1]!;
  return `\\mathit{${escapeText(name)}}`;
}

function baseLatex(base: string): string {
  if (GREEK.has(base)) return `\\${base}`;
  return base.length === 1 ? base : `\\mathit{${escapeText(base)}}`;
}

function escapeText(s: string): string {
  return s.replace(/[^A-Za-z0-9,]/g, '');
}

/** `q2 + 0.3`, `q2 - alpha`, `q2 + (a - b)`: a joint angle plus its constant offset. */
export function offsetAngleText(base: string, offset: string, latex = false): string {
  const single = !/[^(]\s[+-]\s/.test(offset.replace(/\([^()]*\)/g, '()'));
  if (single && offset.startsWith('-')) return `${base} - ${offset.slice(1)}`;
  if (single) return `${base} + ${offset}`;
  return latex ? `${base} + \\left(${offset}\\right)` : `${base} + (${offset})`;
}

export interface Printers {
  text(p: Poly): string;
  latex(p: Poly): string;
}

/** Plain-text name of variable `index`. `printers` prints the arguments of constants. */
export function varText(index: number, style: NameStyle, printers: Printers): string {
  const v = varInfo(index);
  switch (v.kind) {
    case 'sin':
    case 'cos':
      if (v.angleSum ?? v.absolute) {
        const joints = (v.angleSum ?? v.absolute)!;
        const short = style.trig === 'short' && joints.every((j) => j < 10);
        return short
          ? `${v.kind === 'sin' ? 'S' : 'C'}${joints.join('')}`
          : `${v.kind}(${joints.map((j) => `q${j}`).join(' + ')})`;
      }
      if (v.joint !== undefined) {
        if (v.arg)
          return `${v.kind}(${offsetAngleText(`q${v.joint}`, printers.text(v.arg as Poly))})`;
        return style.trig === 'short'
          ? `${v.kind === 'sin' ? 'S' : 'C'}${v.joint}`
          : `${v.kind}(q${v.joint})`;
      }
      return `${v.kind}(${printers.text(v.arg as Poly)})`;
    case 'atom':
      return v.atomFn === 'sqrt'
        ? `sqrt(${printers.text(v.arg as Poly)})`
        : `(1/(${printers.text(v.arg as Poly)}))`;
    case 'base':
      return v.text!;
    default:
      return v.name;
  }
}

export function varLatex(index: number, style: NameStyle, printers: Printers): string {
  const v = varInfo(index);
  switch (v.kind) {
    case 'sin':
    case 'cos':
      if (v.angleSum ?? v.absolute) {
        const joints = (v.angleSum ?? v.absolute)!;
        const short = style.trig === 'short' && joints.every((j) => j < 10);
        return short
          ? `${v.kind === 'sin' ? 'S' : 'C'}_{${joints.join('')}}`
          : `\\${v.kind}\\left(${joints.map((j) => `q_{${j}}`).join(' + ')}\\right)`;
      }
      if (v.joint !== undefined) {
        if (v.arg)
          return `\\${v.kind}\\left(${offsetAngleText(`q_{${v.joint}}`, printers.latex(v.arg as Poly), true)}\\right)`;
        return style.trig === 'short'
          ? `${v.kind === 'sin' ? 'S' : 'C'}_{${v.joint}}`
          : `\\${v.kind} q_{${v.joint}}`;
      }
      return `\\${v.kind}\\left(${printers.latex(v.arg as Poly)}\\right)`;
    case 'atom':
      return v.atomFn === 'sqrt'
        ? `\\sqrt{${printers.latex(v.arg as Poly)}}`
        : `\\frac{1}{${printers.latex(v.arg as Poly)}}`;
    case 'q':
      return `q_{${v.joint}}`;
    case 'qd':
      return `\\dot{q}_{${v.joint}}`;
    case 'qdd':
      return `\\ddot{q}_{${v.joint}}`;
    case 'phid':
      return `\\dot{\\varphi}_{${v.joint}}`;
    case 'phidd':
      return `\\ddot{\\varphi}_{${v.joint}}`;
    case 'sgn':
      return `\\operatorname{sgn}(\\dot{q}_{${v.joint}})`;
    case 'pi':
      return '\\pi';
    case 'base':
      return v.latex!;
    default:
      return symbolLatex(v.name);
  }
}
