// The one string of dist/template.html a writer replaces with the data JSON
// (FORMAT.md, "Inlining"). It is a valid JS expression on its own (a comment
// then null), so the bare template opens and reports "no data".
export const PLACEHOLDER = '/*KANEDYN_DATA*/null';

// JSON text made safe inside an inline <script>: "</" becomes "<\/" (the
// same string in JSON), so "</script>" in a name cannot end the script, and
// "<!--" becomes "\u003C!--". Both are plain JSON escapes.
export function scriptSafeJson(jsonText) {
  return jsonText.replace(/<\//g, '<\\/').replace(/<!--/g, '\\u003C!--');
}

export function inlineData(template, jsonText) {
  const at = template.indexOf(PLACEHOLDER);
  if (at < 0 || template.indexOf(PLACEHOLDER, at + 1) >= 0)
    throw new Error(`the template must contain ${PLACEHOLDER} exactly once`);
  return template.slice(0, at) + scriptSafeJson(jsonText) + template.slice(at + PLACEHOLDER.length);
}
