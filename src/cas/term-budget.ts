/**
 * A budget on the polynomial work of one derivation: the term operations that Poly
 * arithmetic performs (each term product of a multiplication, each term of a sum or a
 * derivative), counted as they happen. Expanded closed forms grow
 * exponentially with generic geometry (a 6R arm with generic twists would build billions
 * of terms and exhaust memory after minutes), so a derivation runs within a budget and
 * stops early, saying how far it got, instead.
 */
/** Why a robot's expanded equations are large, and what to give instead (the message's end). */
export interface SizeAdvice {
  /** what makes them large, as a sentence without its full stop */
  readonly cause: string;
  /** what to give instead, as a clause ("give …") */
  readonly remedy: string;
}

/** The advice when nothing named the cause (derive always does: dynamics/size-advice.ts). */
export const DEFAULT_SIZE_ADVICE: SizeAdvice = {
  cause: 'Its expanded equations are huge',
  remedy: 'give twists that are multiples of 90 degrees',
};

export class TermBudgetExceeded extends Error {
  override readonly name = 'TermBudgetExceeded';
  /** why this robot's equations are large and what to give instead (set by derive) */
  advice?: SizeAdvice;
  constructor(
    /** the budget, in terms of the closed form (the work allowed is WORK_PER_TERM times it) */
    readonly maxTerms: number,
    /** how far the derivation got */
    readonly stage: string,
    /** the closed form's size when it was complete but too large, else undefined */
    readonly terms?: number,
  ) {
    super(
      terms !== undefined
        ? `the expanded equations have ${terms.toLocaleString('en')} terms, more than the budget of ${maxTerms.toLocaleString('en')}`
        : `the expanded equations grew past the budget of ${maxTerms.toLocaleString('en')} terms (stopped in ${stage})`,
    );
  }
}

/**
 * The default budget: the closed form's terms (D, the Christoffel symbols, G and τ). The
 * fully symbolic 7-joint example has 154,570 and is printed in about 3 s; printing costs
 * some 10-30 µs a term, so this bounds a derivation and its printing to seconds.
 */
export const DEFAULT_MAX_TERMS = 400_000;

/**
 * Term operations (products, and terms added or differentiated) allowed per term of the
 * budget. The examples use 3.5-6 per term of their result (the fully symbolic 7-joint arm
 * 549,000 for 154,570), random numeric 7R arms up to about 10; a 6R or 7R arm with generic
 * twists stops within 15-20 s.
 */
export const WORK_PER_TERM = 12;

let limit = Infinity;
let used = 0;
let stage = 'the derivation';

/**
 * Runs `work` with at most WORK_PER_TERM × `maxTerms` term products; nested budgets
 * restore the outer one.
 */
export function withTermBudget<T>(maxTerms: number, work: () => T): T {
  const saved = [limit, used, stage] as const;
  limit = maxTerms * WORK_PER_TERM;
  used = 0;
  try {
    return work();
  } finally {
    [limit, used, stage] = saved;
  }
}

/** Names what is being built, for the message. */
export function budgetStage(name: string): void {
  stage = name;
}

/** Counts `n` term products; throws TermBudgetExceeded past the budget. */
export function spendTerms(n: number): void {
  used += n;
  if (used > limit) throw new TermBudgetExceeded(Math.round(limit / WORK_PER_TERM), stage);
}
