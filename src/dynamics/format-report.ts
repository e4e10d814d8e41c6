/** The printed derivation in one of the output formats of `dynagen derive --format`. */
import { latexDocument } from './latex-document';
import type { DerivationReport } from './report';
import { textReport } from './text-report';

export const OUTPUT_FORMATS = ['text', 'latex', 'json'] as const;
export type OutputFormat = (typeof OUTPUT_FORMATS)[number];

/** text: one `name = …` line per entry; latex: a standalone document; json: the report. */
export function formatReport(report: DerivationReport, format: OutputFormat): string {
  if (format === 'json') return JSON.stringify(report, null, 1) + '\n';
  if (format === 'latex') return latexDocument(report);
  return textReport(report);
}
