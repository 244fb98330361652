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

// An item that opens target ({kind, id, frame}) in the player, and says so on its link; a take or clip also gets a
// "+" that adds it to the composition being built (the compose panel's api.addPart).
export function opener(text, api, target) {
  const li = item(text, () => api.open(target.kind, target.id, target.frame), target);
  if (target.kind === 'take' || target.kind === 'clip') li.appendChild(adder(api, target.kind + ':' + target.id));
  return li;
}

// The "+" of a list item: adds `ref` as a part of the composition.
export function adder(api, ref) {
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'add-part';
  button.textContent = '+';
  button.title = 'Add ' + ref + ' to the composition (Compose)';
  button.setAttribute('aria-label', 'Add ' + ref + ' to the composition');
  button.addEventListener('click', () => { if (api.addPart) api.addPart(ref); });
  return button;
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
