/**
 * An XML document's elements with their places in the text: what a writer needs to change
 * one element of a user's file and leave every other byte (comments, spacing, attribute order,
 * unknown tags) as it was, as urdfdom-style round-trips do. Not a validating parser: the file
 * has been read by urdf-model.ts (fast-xml-parser) first, which refuses what is not
 * well-formed; this only finds where each element starts and ends.
 *
 * Comments, processing instructions, CDATA and the DOCTYPE are skipped; an element is
 * `<name attr="…" …>` … `</name>` or `<name … />`. Iterative (a hostile file may nest deeply).
 */

export interface XmlAttr {
  readonly value: string;
  /** [start, end) of the whole `name="value"` in the text */
  readonly start: number;
  readonly end: number;
}

export interface XmlSpan {
  readonly name: string;
  readonly attrs: ReadonlyMap<string, XmlAttr>;
  /** [start, end) of the whole element, `<` of its start tag to `>` of its end tag */
  readonly start: number;
  end: number;
  /** the `>` of the start tag + 1 (where its content begins) */
  readonly openEnd: number;
  /** the `<` of the end tag (openEnd − 2 … for `<x/>`: the `/` of it) */
  closeStart: number;
  readonly selfClosing: boolean;
  readonly children: XmlSpan[];
}

export class XmlSpanError extends Error {
  override readonly name = 'XmlSpanError';
}

const NAME = /[^\s/>=]+/y;
const ATTR = /\s*([^\s/>=]+)\s*=\s*("([^"]*)"|'([^']*)')/y;

/** The document's root element, its descendants inside. */
export function xmlSpans(text: string): XmlSpan {
  const top: XmlSpan[] = [];
  const stack: XmlSpan[] = [];
  let at = 0;
  const skipTo = (marker: string, from: number) => {
    const k = text.indexOf(marker, from);
    if (k < 0) throw new XmlSpanError(`unterminated markup at offset ${from}`);
    return k + marker.length;
  };
  for (;;) {
    const lt = text.indexOf('<', at);
    if (lt < 0) break;
    if (text.startsWith('<!--', lt)) at = skipTo('-->', lt + 4);
    else if (text.startsWith('<?', lt)) at = skipTo('?>', lt + 2);
    else if (text.startsWith('<![CDATA[', lt)) at = skipTo(']]>', lt + 9);
    else if (text.startsWith('<!', lt)) {
      // a DOCTYPE, with an internal subset in [ … ] perhaps
      const bracket = text.indexOf('[', lt);
      const close = text.indexOf('>', lt);
      at = bracket >= 0 && bracket < close ? skipTo('>', skipTo(']', bracket)) : skipTo('>', lt);
    } else if (text[lt + 1] === '/') {
      const gt = skipTo('>', lt);
      const name = text.slice(lt + 2, gt - 1).trim();
      const open = stack.pop();
      if (!open || open.name !== name)
        throw new XmlSpanError(`</${name}> at offset ${lt} closes no open <${name}>`);
      open.closeStart = lt;
      open.end = gt;
      at = gt;
    } else {
      NAME.lastIndex = lt + 1;
      const m = NAME.exec(text);
      if (!m) throw new XmlSpanError(`a tag without a name at offset ${lt}`);
      const attrs = new Map<string, XmlAttr>();
      let k = NAME.lastIndex;
      for (;;) {
        ATTR.lastIndex = k;
        const a = ATTR.exec(text);
        if (!a) break;
        const start = a.index + a[0].length - a[0].trimStart().length;
        attrs.set(a[1]!, { value: a[3] ?? a[4]!, start, end: ATTR.lastIndex });
        k = ATTR.lastIndex;
      }
      while (/\s/.test(text[k] ?? '')) k++;
      const selfClosing = text[k] === '/';
      const gt = skipTo('>', k);
      const span: XmlSpan = {
        name: m[0],
        attrs,
        start: lt,
        end: gt,
        openEnd: gt,
        closeStart: selfClosing ? gt - 2 : gt,
        selfClosing,
        children: [],
      };
      (stack.length > 0 ? stack[stack.length - 1]!.children : top).push(span);
      if (!selfClosing) stack.push(span);
      at = gt;
    }
  }
  if (stack.length > 0) throw new XmlSpanError(`<${stack[stack.length - 1]!.name}> is not closed`);
  if (top.length !== 1) throw new XmlSpanError('the document has no single root element');
  return top[0]!;
}

/** The start of `span`'s line and its indentation (the spaces before it on its line). */
export function indentOf(
  text: string,
  span: { start: number },
): { lineStart: number; indent: string } {
  let s = span.start;
  while (s > 0 && (text[s - 1] === ' ' || text[s - 1] === '\t')) s--;
  return { lineStart: s, indent: text.slice(s, span.start) };
}

/** An edit: replace [start, end) by text. */
export interface TextEdit {
  readonly start: number;
  readonly end: number;
  readonly text: string;
}

/** The text with the edits made (they may not overlap; order does not matter). */
export function applyEdits(text: string, edits: readonly TextEdit[]): string {
  const sorted = [...edits].sort((a, b) => a.start - b.start || a.end - b.end);
  const out: string[] = [];
  let at = 0;
  for (const e of sorted) {
    if (e.start < at) throw new XmlSpanError(`overlapping edits at offset ${e.start}`);
    out.push(text.slice(at, e.start), e.text);
    at = e.end;
  }
  out.push(text.slice(at));
  return out.join('');
}

/** An attribute value written for XML (quotes and markup escaped). */
export function xmlAttrText(s: string): string {
  return s.replace(/[<>&"]/g, (c) => `&#${c.charCodeAt(0)};`);
}
