// Modal dialogs: a confirmation, the API token entry and the shortcut help.
import { h } from "./dom";

function open(content: HTMLElement, onClose: () => void): () => void {
  const backdrop = h("div", { class: "modal-backdrop" }, content);
  const close = () => {
    backdrop.remove();
    document.removeEventListener("keydown", onKey, true);
    onClose();
  };
  const onKey = (e: KeyboardEvent) => {
    if (e.key === "Escape") {
      e.stopPropagation();
      close();
    }
  };
  document.addEventListener("keydown", onKey, true);
  backdrop.addEventListener("mousedown", (e) => e.target === backdrop && close());
  document.body.append(backdrop);
  return close;
}

export function confirmDialog(title: string, body: string, action: string): Promise<boolean> {
  return new Promise((resolve) => {
    let answer = false;
    const ok = h("button", { class: "btn danger", "data-testid": "confirm-ok" }, action);
    const cancel = h("button", { class: "btn" }, "Cancel");
    const dialog = h("div", { class: "modal", role: "dialog" }, h("h2", {}, title), h("p", {}, body), h("div", { class: "modal-actions" }, cancel, ok));
    const close = open(dialog, () => resolve(answer));
    ok.addEventListener("click", () => {
      answer = true;
      close();
    });
    cancel.addEventListener("click", close);
    ok.focus();
  });
}

export function tokenDialog(current: string, reason: string): Promise<string | null> {
  return new Promise((resolve) => {
    let value: string | null = null;
    const input = h("input", { type: "password", class: "input", placeholder: "API token secret", autocomplete: "off", spellcheck: "false" });
    input.value = current;
    const save = h("button", { class: "btn primary" }, "Use token");
    const forget = h("button", { class: "btn" }, "Forget");
    const dialog = h(
      "div",
      { class: "modal", role: "dialog" },
      h("h2", {}, "API token"),
      h("p", {}, reason || "This server requires an API token. Create one with `asbuiltd tokens add NAME` and paste the secret it prints."),
      input,
      h("p", { class: "hint" }, "Kept in this browser's local storage and sent as Authorization: Bearer on every call."),
      h("div", { class: "modal-actions" }, forget, save),
    );
    const close = open(dialog, () => resolve(value));
    save.addEventListener("click", () => {
      value = input.value.trim();
      close();
    });
    forget.addEventListener("click", () => {
      value = "";
      close();
    });
    input.addEventListener("keydown", (e) => e.key === "Enter" && save.click());
    setTimeout(() => input.focus(), 0);
  });
}

export const SHORTCUTS: [string, string][] = [
  ["O", "Orbit (drag to rotate, right-drag to pan, wheel to zoom)"],
  ["P", "Pick points on a pipe"],
  ["N", "New object: next picks are another pipe"],
  ["Backspace", "Remove the last pick"],
  ["G / C", "Pick the ground / component seed for measure"],
  ["Enter", "Submit fit_pipes with the picked objects"],
  ["M", "Submit measure with the ground and component seeds"],
  ["B", "Submit bim_update: the open scan against the chosen design model (IFC)"],
  ["F", "Frame the whole cloud"],
  ["1–5", "Colour by height, intensity, RGB, segment, class"],
  ["+ / −", "Point size"],
  ["U", "Upload a file"],
  ["Esc", "Back to orbit, close dialogs"],
  ["?", "This help"],
];

export function helpDialog(): void {
  const rows = SHORTCUTS.map(([k, v]) => h("tr", {}, h("td", {}, h("kbd", {}, k)), h("td", {}, v)));
  const closeButton = h("button", { class: "btn" }, "Close");
  const dialog = h("div", { class: "modal wide", role: "dialog" }, h("h2", {}, "Keyboard shortcuts"), h("table", { class: "shortcuts" }, ...rows), h("div", { class: "modal-actions" }, closeButton));
  const close = open(dialog, () => {});
  closeButton.addEventListener("click", close);
}
