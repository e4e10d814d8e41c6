/**
 * Text arriving in chunks (a file read block by block, a browser stream) cut into lines,
 * numbered from 1, with no line longer than MAX_LINE: the logs' reader in the command line
 * (cli/io.ts readLines) and in the page's worker (worker/handler.ts) alike.
 */
import { LogError } from './log-stream';

export const MAX_LINE = 1 << 20;

export class LineSplitter {
  private rest = '';
  private lineNo = 0;

  constructor(private readonly line: (text: string, lineNo: number) => void) {}

  /** The next chunk; each line it completes goes to `line`. */
  push(chunk: string): void {
    const text = this.rest + chunk;
    let start = 0;
    for (let nl = text.indexOf('\n'); nl >= 0; nl = text.indexOf('\n', start)) {
      this.line(text.slice(start, nl), ++this.lineNo);
      start = nl + 1;
    }
    this.rest = text.slice(start);
    if (this.rest.length > MAX_LINE)
      throw new LogError(`line ${this.lineNo + 1} is longer than 1 MiB`);
  }

  /** The end of the text: its last line, if it has no newline. */
  end(): void {
    if (this.rest !== '') this.line(this.rest, ++this.lineNo);
    this.rest = '';
  }
}
