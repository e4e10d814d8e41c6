import { describe, expect, it } from 'vitest';
import { sizeAdvice } from '../../src/dynamics/size-advice';
import { derive } from '../../src/dynamics/derive';
import { TermBudgetExceeded } from '../../src/cas/term-budget';
import { parseRobotOrThrow } from '../../src/robot/parse';
import { genericArm } from '../helpers/generic-robots';
import { planarArm } from '../helpers/planar-arm';
import { mobileManipulatorUrdf } from '../helpers/mobile-manipulator';
import { importUrdf } from '../../src/urdf/urdf-import';

const GENERIC = /^Generic twists and offsets/;

describe('the advice of the term budget names what makes the equations large', () => {
  it('generic decimal twists, symbolic twists', () => {
    expect(sizeAdvice(parseRobotOrThrow(genericArm(6, 'decimal'))).cause).toMatch(GENERIC);
    expect(sizeAdvice(parseRobotOrThrow(genericArm(6, 'symbolic'))).cause).toMatch(GENERIC);
  });
  it('a long planar chain with symbolic inertials: the chain, and numbers as the remedy', () => {
    const a = sizeAdvice(parseRobotOrThrow(planarArm(20)));
    expect(a.cause).toMatch(/^A chain of 20 joints with symbolic masses/);
    expect(a.remedy).toMatch(/give numbers/);
  });
  it('a robot whose every number is given: nothing called symbolic, and what to read instead', () => {
    const text = mobileManipulatorUrdf(40);
    const a = sizeAdvice(parseRobotOrThrow(importUrdf(text).doc));
    expect(a.cause).toBe(
      'A tree of 40 joints makes the expanded equations too large to print whole, every number given as it is',
    );
    expect(a.cause).not.toMatch(/symbolic/);
    expect(a.remedy).toMatch(/significan.*--tip/);
  });
  it('quarter turns, in radians, degrees or as URDF writes them, are not generic', () => {
    const link = (alpha: unknown) => ({ type: 'R', a: 1, alpha, mass: 1 });
    for (const alpha of ['pi/2', '-90 deg', 1.57079632679, 0, 'pi'])
      expect(sizeAdvice(parseRobotOrThrow({ links: [link(alpha)] })).cause).not.toMatch(GENERIC);
    expect(sizeAdvice(parseRobotOrThrow({ links: [link(0.3)] })).cause).toMatch(GENERIC);
  });
  it('URDF joints: an oblique axis or a generic rpy is generic', () => {
    const joint = (rpy: unknown[], axis: unknown[]) => ({
      convention: 'urdf',
      links: [{ type: 'R', xyz: [0, 0, 1], rpy, axis, mass: 1 }],
    });
    expect(sizeAdvice(parseRobotOrThrow(joint([0, 'pi/2', 0], [0, 0, 1]))).cause).not.toMatch(
      GENERIC,
    );
    expect(sizeAdvice(parseRobotOrThrow(joint([0.2, 0, 0], [0, 0, 1]))).cause).toMatch(GENERIC);
    expect(sizeAdvice(parseRobotOrThrow(joint([0, 0, 0], [0, 0.6, 0.8]))).cause).toMatch(GENERIC);
  });
  it('derive attaches it to the budget error', () => {
    try {
      derive(parseRobotOrThrow(planarArm(6)), { maxTerms: 100 });
      expect.unreachable();
    } catch (e) {
      expect(e).toBeInstanceOf(TermBudgetExceeded);
      expect((e as TermBudgetExceeded).advice?.cause).toMatch(/^A chain of 6 joints/);
    }
  });
});
