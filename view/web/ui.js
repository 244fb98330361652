// Small pieces the panels share: list items that open a motion, and a list's error or empty line.

// A list item whose link runs onClick; `target` ({kind, id, frame}) is kept on the link as data-kind, data-id
// and data-frame, saying where it jumps.
export function item(text, onClick, target) {
  const li = document.createElement('li');
  const link = document.createElement('a');
  link.href = '#';
  link.textContent = text;
  if (target) {
    link.dataset.kind = target.kind;
    link.dataset.id = String(target.id);
    link.dataset.frame = String(target.frame);
  }
  link.addEventListener('click', (e) => { e.preventDefault(); onClick(); });
  li.appendChild(link);
  return li;
}

// An item that opens target ({kind, id, frame}) in the player, and says so on its link.
export function opener(text, api, target) {
  return item(text, () => api.open(target.kind, target.id, target.frame), target);
}

// A list item of plain text (className 'error' for a failure).
export function line(text, className) {
  const li = document.createElement('li');
  li.textContent = text;
  if (className) li.className = className;
  return li;
}

// Shows a failure as the list's only item.
export function say(list, error) {
  list.replaceChildren(line(String((error && error.message) || error), 'error'));
}
