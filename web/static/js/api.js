// The page's only door to the server: fetch with JSON in and out, and every failure turned
// into an ApiError whose message a person can read. The server answers errors as RFC 9457
// problem+json ({status, code, detail, pointer}); a network failure or a non-JSON answer
// becomes the same shape, so the rest of the page handles one kind of error.

export class ApiError extends Error {
  constructor({ status = 0, code = 'Network', detail = '', pointer = undefined, title = '' }) {
    super(detail || title || `request failed (${status})`);
    this.status = status;
    this.code = code;
    this.detail = detail;
    this.pointer = pointer;
  }
}

// Names for the JSON pointers of a route request, so that "/to" reads as "the destination".
const FIELDS = {
  '/from': 'the start',
  '/to': 'the destination',
  '/depart': 'the departure time',
  '/charging': 'the charging mode',
  '/charging_model': 'the charging model',
  '/algorithm': 'the algorithm',
  '/algorithms': 'the algorithms',
  '/reserve': 'the battery reserve',
  '/time_step_min': 'the time step',
  f: 'the file format',
  // the fleet's requests: a mission (one per request from the page), a weather report, a simulation
  '/missions/*/to': 'the destination',
  '/missions/*/release': 'the release time',
  '/missions/*/weight': 'the weight',
  '/missions/*/id': 'the mission\'s id',
  '/geometry': 'the drawn area',
  '/properties/kind': 'the kind of weather',
  '/properties/from': 'the report\'s start',
  '/properties/to': 'the report\'s end',
  '/properties/factor': 'the charging factor',
  '/properties/id': 'the report\'s id',
  '/generate/count': 'the number of missions',
  '/generate/date': 'the day',
  '/generate/seed': 'the seed',
  '/uavs_per_store': 'the UAVs per store',
  '/planner': 'the planner',
  at: 'the slider\'s time',
};

// A pointer's name: exact, or with its array indexes left out (/missions/0/to).
function fieldName(pointer) {
  return FIELDS[pointer] || FIELDS[pointer.replace(/\/\d+(?=\/|$)/g, '/*')] || pointer;
}

// One sentence or two for a person: what went wrong and, when the server says where, where.
export function describe(error) {
  if (!(error instanceof ApiError)) return `Something went wrong in the page: ${error.message}`;
  if (error.code === 'Network')
    return `The server did not answer (${error.detail}). Is sunroute serve still running?`;
  const lead = {
    NoRoute: 'No route:',
    NotFound: 'Not found:',
    TooBig: 'Too big:',
    Unsupported: 'Not accepted:',
    Unavailable: 'The server is busy or its database is unavailable:',
    Internal: 'The server failed:',
    SimulationFailed: 'The simulation failed:',
  }[error.code] || 'The server refused this:';
  let text = `${lead} ${stripPrefix(error.detail || error.message)}`;
  // An import's detail already starts with its pointer (file, layer, feature, field).
  if (error.pointer !== undefined && error.pointer !== '' && !text.includes(error.pointer)) {
    const where = fieldName(error.pointer);
    text += ` (at ${where})`;
  }
  return text;
}

// "no route: no chain..." already says "no route"; the lead says it once.
function stripPrefix(detail) {
  return detail.replace(/^no route:\s*/i, '');
}

async function parse(response) {
  const type = response.headers.get('Content-Type') || '';
  if (response.ok) {
    if (response.status === 204) return null;
    return type.includes('json') ? response.json() : response.text();
  }
  let problem = { status: response.status, code: 'Http', detail: response.statusText };
  if (type.includes('json')) {
    try {
      problem = { ...problem, ...(await response.json()) };
    } catch {
      // a body that is not JSON: the status line is all there is
    }
  }
  throw new ApiError(problem);
}

async function send(path, options = {}) {
  let response;
  try {
    response = await fetch(path, options);
  } catch (error) {
    throw new ApiError({ code: 'Network', detail: error.message });
  }
  const body = await parse(response);
  return { body, response };
}

export async function get(path) {
  return (await send(path)).body;
}

// POST a JSON body; answers the parsed body and the Location header (new routes and maps).
export async function post(path, body) {
  const { body: answer, response } = await send(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
  });
  return { body: answer, location: response.headers.get('Location') };
}

// POST raw bytes (a map upload) with the given query parameters.
export async function upload(path, file, params) {
  const query = new URLSearchParams(Object.entries(params).filter(([, v]) => v));
  const { body, response } = await send(`${path}?${query}`, {
    method: 'POST',
    headers: { 'Content-Type': 'application/octet-stream' },
    body: file,
  });
  return { body, location: response.headers.get('Location') };
}
