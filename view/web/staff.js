// The Labanotation staff beside the figure: the library's SVG (drawn in one column, time running up from 0 at
// the bottom staff line to the motion's duration at the top), a cursor at the current time, click to seek.
export class Staff {
  constructor(container, onSeek) {
    this.container = container;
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

  // The drawn size of the staff's units, measured when it is shown and when the window changes size: measuring it
  // at every frame would lay the page out again at every frame, right after the cursor moved.
  measure() {
    if (!this.svg) return;
    this.scale = this.svg.getBoundingClientRect().height / parseFloat(this.svg.getAttribute('height'));
    this.offsetTop = this.svg.offsetTop;
    if (!this.listening) {
      this.listening = true;
      window.addEventListener('resize', () => this.measure());
    }
  }

  // Moves the cursor to time t and keeps it in view. While playing (`often`), whether the cursor is still in view
  // is checked four times a second: reading the box's scroll position lays the page out.
  setTime(t, often = false) {
    if (!this.cursor) return;
    const y = this.yOf(t);
    this.cursor.setAttribute('y1', y);
    this.cursor.setAttribute('y2', y);
    const now = performance.now();
    if (often && now - (this.lastViewCheck || 0) < 250) return;
    this.lastViewCheck = now;
    if (!often) this.measure();
    const box = this.container.parentElement;
    const top = this.offsetTop + y * this.scale;
    if (top < box.scrollTop + 40 || top > box.scrollTop + box.clientHeight - 40) {
      box.scrollTop = top - box.clientHeight / 2;
    }
  }
}
