// The Labanotation staves beside the figures: the library's SVG (drawn in one column, time running up from 0 at
// the bottom staff line to the motion's duration at the top), a cursor at the current time, click to seek; one
// staff per dancer side by side (Staves), their time scales equal and their starts aligned, in one scrolling panel.
export class Staff {
  // `container` holds the SVG; `box` is the scrolling panel.
  constructor(container, onSeek, box = container.parentElement) {
    this.container = container;
    this.box = box;
    this.onSeek = onSeek;
    this.svg = null;
    this.cursor = null;
    this.duration = 0;
  }

  clear(message) {
    this.container.textContent = message || '';
    this.svg = null;
    this.cursor = null;
  }

  // Shows `svgText` for a motion of `duration` seconds; marks = [{from_s, to_s, label}] are drawn as bands.
  show(svgText, duration, marks = []) {
    this.container.innerHTML = svgText;
    this.svg = this.container.querySelector('svg');
    this.duration = duration;
    if (!this.svg) return this.clear('the score could not be drawn');
    // The first staff line runs from the start (its y1, at the bottom) to the end (its y2, at the top).
    const line = this.svg.querySelector('g.staff line');
    this.yBottom = parseFloat(line.getAttribute('y1'));
    this.yTop = parseFloat(line.getAttribute('y2'));
    const ns = 'http://www.w3.org/2000/svg';
    const width = parseFloat(this.svg.getAttribute('width'));
    for (const mark of marks) {
      const band = document.createElementNS(ns, 'rect');
      const y0 = this.yOf(mark.to_s), y1 = this.yOf(mark.from_s);
      band.setAttribute('x', 0);
      band.setAttribute('width', width);
      band.setAttribute('y', y0);
      band.setAttribute('height', Math.max(1, y1 - y0));
      band.setAttribute('class', 'staff-mark staff-mark-' + mark.kind);
      band.setAttribute('data-role', 'staff-mark');
      band.setAttribute('data-label', mark.label);
      this.svg.insertBefore(band, this.svg.querySelector('g.staff'));
      const text = document.createElementNS(ns, 'text');
      text.setAttribute('x', width - 4);
      text.setAttribute('y', y1 - 4);
      text.setAttribute('text-anchor', 'end');
      text.setAttribute('class', 'staff-mark-label');
      text.textContent = mark.label;
      this.svg.appendChild(text);
    }
    this.cursor = document.createElementNS(ns, 'line');
    this.cursor.setAttribute('data-role', 'staff-cursor');
    this.cursor.setAttribute('x1', 0);
    this.cursor.setAttribute('x2', width);
    this.cursor.setAttribute('stroke', '#d0021b');
    this.cursor.setAttribute('stroke-width', 2);
    this.svg.appendChild(this.cursor);
    this.measure();
    this.svg.addEventListener('click', (event) => {
      const point = this.svg.createSVGPoint();
      point.x = event.clientX;
      point.y = event.clientY;
      const local = point.matrixTransform(this.svg.getScreenCTM().inverse());
      this.onSeek(this.timeOf(local.y));
    });
  }

  yOf(t) {
    return this.yBottom - (t / this.duration) * (this.yBottom - this.yTop);
  }

  timeOf(y) {
    return Math.min(this.duration, Math.max(0, ((this.yBottom - y) / (this.yBottom - this.yTop)) * this.duration));
  }

  // Where the staff's units land in the scrolling panel, measured when it is shown and when the window changes
  // size: measuring it at every frame would lay the page out again at every frame, right after the cursor moved.
  // (An SVG element has no offsetTop: its top is measured from the two boxes.)
  measure() {
    if (!this.svg) return;
    const box = this.box;
    const svgBox = this.svg.getBoundingClientRect();
    this.scale = svgBox.height / parseFloat(this.svg.getAttribute('height'));
    this.svgTop = svgBox.top - box.getBoundingClientRect().top + box.scrollTop;
    if (!this.listening) {
      this.listening = true;
      window.addEventListener('resize', () => this.measure());
    }
  }

  // The cursor's top in the panel's scrolled content, in CSS pixels.
  cursorTop(t) { return this.svgTop + this.yOf(t) * this.scale; }

  // Moves the cursor to time t and keeps it in view: when it comes within a sixth of the panel's height of an edge
  // (or leaves it), the panel scrolls so that the cursor sits a quarter of the way in from the edge it moves away
  // from, leaving the most of what comes next in view (time runs up the staff: playing forward the cursor climbs,
  // so it is placed low; in reverse, high). While playing (`often`), whether the cursor is still in view is checked
  // ten times a second: reading the panel's scroll position lays the page out. `smooth` scrolls smoothly (playing,
  // stepping); opening and seeking jump.
  setTime(t, { often = false, direction = 1, smooth = true, follow = true } = {}) {
    if (!this.cursor) return;
    const y = this.yOf(Math.min(this.duration, Math.max(0, t)));
    this.cursor.setAttribute('y1', y);
    this.cursor.setAttribute('y2', y);
    if (!follow) return;
    const now = performance.now();
    if (often && now - (this.lastViewCheck || 0) < 100) return;
    this.lastViewCheck = now;
    if (!often) this.measure();
    const box = this.box;
    const top = this.cursorTop(t);
    const height = box.clientHeight, margin = height / 6;
    const scrolled = this.scrollTarget !== undefined && now - this.scrollStarted < 600 ? this.scrollTarget : box.scrollTop;
    if (top >= scrolled + margin && top <= scrolled + height - margin) return;
    const wanted = top - (direction >= 0 ? 0.75 : 0.25) * height;
    const limit = Math.max(0, box.scrollHeight - height);
    this.scrollTarget = Math.min(limit, Math.max(0, wanted));
    this.scrollStarted = now;
    box.scrollTo({ top: this.scrollTarget, behavior: smooth ? 'smooth' : 'instant' });
  }

  // Whether the cursor is inside the panel's visible part now (for tests and the status line).
  cursorInView() {
    if (!this.cursor) return false;
    const box = this.box.getBoundingClientRect();
    const cursor = this.cursor.getBoundingClientRect();
    return cursor.top >= box.top && cursor.bottom <= box.bottom;
  }
}

// One staff per dancer, side by side in `container` (inside the scrolling panel), each titled, the bottoms (time 0)
// aligned and a dancer who starts `offset` seconds later raised by that much time; one cursor time across them.
// The first staff keeps the cursor in view (the others scroll with it).
export class Staves {
  constructor(container, onSeek) {
    this.container = container;
    this.box = container.parentElement;
    this.onSeek = onSeek;
    this.staves = [];
    this.offsets = [];
  }

  clear(message) {
    this.container.textContent = message || '';
    this.container.classList.remove('staves-several');
    this.staves = [];
  }

  // parts: [{svg (text, or null for none), duration, marks, offset, title, missing (the message for none)}].
  show(parts) {
    this.container.replaceChildren();
    this.container.classList.toggle('staves-several', parts.length > 1);
    this.staves = [];
    this.offsets = parts.map((p) => p.offset || 0);
    for (const part of parts) {
      const column = document.createElement('div');
      column.className = 'staff-column';
      column.dataset.role = 'staff-column';
      if (parts.length > 1) {
        const heading = document.createElement('div');
        heading.className = 'staff-title';
        heading.textContent = part.title;
        column.appendChild(heading);
      }
      const holder = document.createElement('div');
      column.appendChild(holder);
      this.container.appendChild(column);
      const staff = new Staff(holder, (t) => this.onSeek(t + (part.offset || 0)), this.box);
      if (part.svg) staff.show(part.svg, part.duration, part.marks || []);
      else staff.clear(part.missing);
      this.staves.push(staff);
    }
    this.align();
  }

  // Raises each staff by its offset: its time 0 level with the common time `offset` of the others.
  align() {
    const drawn = this.staves.filter((s) => s.svg);
    if (drawn.length < 2) return;
    for (const [k, staff] of this.staves.entries()) {
      if (!staff.svg) continue;
      staff.measure();
      const pixelsPerSecond = (staff.scale * (staff.yBottom - staff.yTop)) / staff.duration;
      staff.container.style.marginBottom = (this.offsets[k] * pixelsPerSecond) + 'px';
    }
  }

  setTime(t, options = {}) {
    let leader = true;
    for (const [k, staff] of this.staves.entries()) {
      if (!staff.svg) continue;
      staff.setTime(t - this.offsets[k], leader ? options : { ...options, follow: false });
      leader = false;
    }
  }

  cursorInView() { return this.staves.some((s) => s.cursorInView()); }
}
