// Undo/redo of documents: a list of snapshots (deep copies) with a cursor. Pushing after an undo
// drops the redo branch. Consecutive pushes with the same non-empty `merge` key replace the top
// entry instead of adding one (a run of edits of one field becomes one undo step).

const clone = (value) => JSON.parse(JSON.stringify(value));

export class DocumentHistory {
  constructor(initial, limit = 200) {
    this.entries = [{ doc: clone(initial), label: 'open', merge: null }];
    this.index = 0;
    this.limit = limit;
    this.listeners = new Set();
  }

  get current() { return clone(this.entries[this.index].doc); }
  get canUndo() { return this.index > 0; }
  get canRedo() { return this.index < this.entries.length - 1; }
  get undoLabel() { return this.canUndo ? this.entries[this.index].label : null; }
  get redoLabel() { return this.canRedo ? this.entries[this.index + 1].label : null; }

  /** Records `doc` as the newest state; returns false when it equals the current one. */
  push(doc, label = 'edit', merge = null) {
    const top = this.entries[this.index];
    if (JSON.stringify(top.doc) === JSON.stringify(doc)) return false;
    this.entries.length = this.index + 1;
    if (merge && top.merge === merge && this.index > 0) {
      top.doc = clone(doc);
    } else {
      this.entries.push({ doc: clone(doc), label, merge });
      this.index++;
      if (this.entries.length > this.limit) {
        this.entries.shift();
        this.index--;
      }
    }
    this.notify();
    return true;
  }

  /** Replaces the whole history with one state (a newly opened volume). */
  reset(doc) {
    this.entries = [{ doc: clone(doc), label: 'open', merge: null }];
    this.index = 0;
    this.notify();
  }

  undo() {
    if (!this.canUndo) return null;
    this.index--;
    this.notify();
    return this.current;
  }

  redo() {
    if (!this.canRedo) return null;
    this.index++;
    this.notify();
    return this.current;
  }

  /** Forgets the merge key of the top entry, so the next push starts a new undo step. */
  seal() { this.entries[this.index].merge = null; }

  onChange(listener) { this.listeners.add(listener); }
  notify() { for (const l of this.listeners) l(this); }
}
