// Screen-space placement of the viewer's HTML labels so that two labels of
// close objects (pipes a few centimetres apart, a pick beside a cylinder) do
// not cover each other: each label, in priority order, takes the first free
// slot of a short ladder above and below where it wants to be, kept inside
// the view; when every slot is taken it takes the one it overlaps least.
// Pure (numbers in, numbers out) so it is tested without a browser.

export interface LabelBox {
  x: number;  // wanted top-left corner, CSS px in the view
  y: number;
  width: number;
  height: number;
}

export interface PlacedLabel {
  x: number;
  y: number;
  moved: boolean;  // not where it wanted to be: the viewer draws a leader line
}

export interface LayoutOptions {
  gap?: number;    // px kept free between two labels (default 3)
  steps?: number;  // slots tried on each side of the wanted position (default 6)
}

function overlap(a: LabelBox, b: LabelBox, gap: number): number {
  const w = Math.min(a.x + a.width + gap, b.x + b.width + gap) - Math.max(a.x, b.x);
  const h = Math.min(a.y + a.height + gap, b.y + b.height + gap) - Math.max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0;
}

function clampInto(box: LabelBox, width: number, height: number): LabelBox {
  const x = Math.max(0, Math.min(box.x, width - box.width));
  const y = Math.max(0, Math.min(box.y, height - box.height));
  return { ...box, x, y };
}

// Candidate slots: the wanted place, then one label height (plus gap) up,
// down, two up, two down, ...
function candidates(box: LabelBox, gap: number, steps: number): LabelBox[] {
  const out: LabelBox[] = [box];
  const step = box.height + gap;
  for (let k = 1; k <= steps; k++) out.push({ ...box, y: box.y - k * step }, { ...box, y: box.y + k * step });
  return out;
}

export function layoutLabels(boxes: readonly LabelBox[], view: { width: number; height: number }, options: LayoutOptions = {}): PlacedLabel[] {
  const gap = options.gap ?? 3;
  const steps = options.steps ?? 6;
  const placed: LabelBox[] = [];
  return boxes.map((wanted) => {
    const start = clampInto(wanted, view.width, view.height);
    let best = start;
    let bestOverlap = Infinity;
    for (const c of candidates(start, gap, steps)) {
      const slot = clampInto(c, view.width, view.height);
      const covered = placed.reduce((sum, p) => sum + overlap(slot, p, gap), 0);
      if (covered < bestOverlap) {
        best = slot;
        bestOverlap = covered;
        if (covered === 0) break;
      }
    }
    placed.push(best);
    return { x: best.x, y: best.y, moved: best.x !== wanted.x || best.y !== wanted.y };
  });
}
