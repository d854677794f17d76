/* lexer.c — the shared lexer of the `.cloud` and `.render` formats (see lexer.h for the
 * lexical rules) and the productions both grammars share: keywords of several words,
 * numbers and the triple.
 *
 * The lexer reads one token ahead at most. Names are the one context-dependent token: a
 * bare name ("data/cloud.txt") would not survive the ordinary rules, so the parser asks
 * for a name explicitly (lexer_peek_name) where its grammar has one. Numbers are
 * converted with strtod, which rounds correctly; it honours LC_NUMERIC, and the programs
 * keep the "C" locale.
 */
#include "lexer.h"

#include "cloud_limits.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void lexer_init(Lexer *lx, const char *path, const char *text, size_t length, Diagnostic *d)
{
    memset(lx, 0, sizeof *lx);
    lx->path = path;
    lx->text = text;
    lx->length = length;
    lx->line = 1;
    lx->diag = d;
}

CloudStatus lexer_error_at(Lexer *lx, CloudStatus status, size_t offset, const char *format, ...)
{
    char message[DIAG_MESSAGE_MAX];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    return diag_set_at(lx->diag, status, lx->path, lx->text, lx->length, offset, "%s", message);
}

/* Copies at most `limit` bytes of the token, not splitting a UTF-8 sequence; returns
 * whether it was cut. */
static int copy_cut(const Lexer *lx, const Token *tok, char *buf, size_t size, size_t limit)
{
    size_t n = tok->length;
    int cut = 0;
    if (n > limit) {
        n = limit;
        while (n > 0 && ((unsigned char)lx->text[tok->offset + n] & 0xC0) == 0x80)
            n--;
        cut = 1;
    }
    if (n >= size)
        n = size - 1;
    memcpy(buf, lx->text + tok->offset, n);
    buf[n] = '\0';
    return cut;
}

void token_text(const Lexer *lx, const Token *tok, char *buf, size_t size)
{
    if (size == 0)
        return;
    if (tok->kind == TOKEN_EOF) {
        snprintf(buf, size, "end of file");
        return;
    }
    char part[LEXER_FOUND_MAX + 1];
    int cut = copy_cut(lx, tok, part, sizeof part, LEXER_FOUND_MAX);
    snprintf(buf, size, "%s%s", part, cut ? "..." : "");
}

void token_describe(const Lexer *lx, const Token *tok, char *buf, size_t size)
{
    if (size == 0)
        return;
    if (tok->kind == TOKEN_EOF) {
        snprintf(buf, size, "end of file");
        return;
    }
    char part[LEXER_FOUND_MAX + 4];
    token_text(lx, tok, part, sizeof part);
    snprintf(buf, size, "'%s'", part);
}

CloudStatus lexer_error_found(Lexer *lx, const Token *tok, const char *format, ...)
{
    char message[DIAG_MESSAGE_MAX];
    char found[LEXER_FOUND_MAX + 8];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    token_describe(lx, tok, found, sizeof found);
    return diag_set_at(lx->diag, CLOUD_ERR_SYNTAX, lx->path, lx->text, lx->length, tok->offset,
                       "%s, found %s", message, found);
}

/* ---- characters ---- */

static int is_space(unsigned char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

static int is_letter(unsigned char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

static int is_digit(unsigned char c)
{
    return c >= '0' && c <= '9';
}

static int is_control(unsigned char c)
{
    return c < 0x20 || c == 0x7f;
}

static unsigned char byte_at(const Lexer *lx, size_t i)
{
    return i < lx->length ? (unsigned char)lx->text[i] : 0;
}

/* The error for a byte no token may start with or contain. */
static CloudStatus bad_byte(Lexer *lx, size_t offset)
{
    unsigned char c = byte_at(lx, offset);
    if (c == 0)
        return lexer_error_at(lx, CLOUD_ERR_SYNTAX, offset, "unexpected NUL byte");
    if (is_control(c))
        return lexer_error_at(lx, CLOUD_ERR_SYNTAX, offset, "unexpected control byte 0x%02X", c);
    if (c >= 0x80)
        return lexer_error_at(lx, CLOUD_ERR_SYNTAX, offset,
                              "unexpected non-ASCII byte 0x%02X (allowed only in comments and "
                              "quoted names)",
                              c);
    return lexer_error_at(lx, CLOUD_ERR_SYNTAX, offset, "unexpected character '%c'", c);
}

/* Skips whitespace and comments. */
static void skip_blank(Lexer *lx)
{
    while (lx->pos < lx->length) {
        unsigned char c = byte_at(lx, lx->pos);
        if (c == '\n') {
            lx->line++;
            lx->pos++;
        } else if (is_space(c)) {
            lx->pos++;
        } else if (c == '#') {
            while (lx->pos < lx->length && lx->text[lx->pos] != '\n')
                lx->pos++;
        } else {
            break;
        }
    }
}

static CloudStatus check_length(Lexer *lx, const Token *tok)
{
    if (tok->length > LEXER_MAX_TOKEN)
        return lexer_error_at(lx, CLOUD_ERR_LIMIT, tok->offset,
                              "token is too long (limit is %d bytes)", LEXER_MAX_TOKEN);
    return CLOUD_OK;
}

/* ---- tokens ---- */

/* digits = digit {digit} .  Returns the position after them. */
static size_t skip_digits(const Lexer *lx, size_t i)
{
    while (is_digit(byte_at(lx, i)))
        i++;
    return i;
}

/* number = [sign] (digits ["." {digit}] | "." digits) [("e"|"E") [sign] digits] .
 * Called at a digit, a '.' before a digit, or a sign before either. */
static CloudStatus lex_number(Lexer *lx, Token *tok)
{
    size_t i = lx->pos;
    int integer = 1;
    if (byte_at(lx, i) == '+' || byte_at(lx, i) == '-')
        i++;
    i = skip_digits(lx, i);
    if (byte_at(lx, i) == '.') {
        integer = 0;
        i = skip_digits(lx, i + 1);
    }
    unsigned char e = byte_at(lx, i);
    if (e == 'e' || e == 'E') {
        size_t j = i + 1;
        if (byte_at(lx, j) == '+' || byte_at(lx, j) == '-')
            j++;
        if (is_digit(byte_at(lx, j))) { /* else the 'e' starts the next word */
            integer = 0;
            i = skip_digits(lx, j);
        }
    }
    tok->kind = TOKEN_NUMBER;
    tok->length = i - lx->pos;
    tok->is_integer = integer;
    CloudStatus status = check_length(lx, tok);
    if (status != CLOUD_OK)
        return status;

    char buf[LEXER_MAX_TOKEN + 1];
    memcpy(buf, lx->text + tok->offset, tok->length);
    buf[tok->length] = '\0';
    errno = 0;
    tok->number = strtod(buf, NULL);
    /* Underflow to zero or a subnormal is a fine finite value; overflow is not. */
    if (isinf(tok->number) || isnan(tok->number))
        return lexer_error_at(lx, CLOUD_ERR_VALUE, tok->offset, "number out of range");
    lx->pos = i;
    return CLOUD_OK;
}

/* string = '"' {char | '\"' | '\\'} '"' .  (on one line; no control bytes but tab) */
static CloudStatus lex_string(Lexer *lx, Token *tok)
{
    size_t i = lx->pos + 1;
    for (;;) {
        if (i >= lx->length || lx->text[i] == '\n' || lx->text[i] == '\r')
            return lexer_error_at(lx, CLOUD_ERR_SYNTAX, tok->offset,
                                  "unfinished quoted name (it must end on its line)");
        unsigned char c = byte_at(lx, i);
        if (c == '"') {
            i++;
            break;
        }
        if (c == '\\') {
            unsigned char next = byte_at(lx, i + 1);
            if (i + 1 < lx->length && (next == '"' || next == '\\')) {
                i += 2;
                continue;
            }
            if (i + 1 >= lx->length || next == '\n' || next == '\r')
                return lexer_error_at(lx, CLOUD_ERR_SYNTAX, tok->offset,
                                      "unfinished quoted name (it must end on its line)");
            if (is_control(next) || next >= 0x80)
                return lexer_error_at(lx, CLOUD_ERR_SYNTAX, i,
                                      "unknown escape in a quoted name (only \\\" and \\\\)");
            return lexer_error_at(lx, CLOUD_ERR_SYNTAX, i,
                                  "unknown escape '\\%c' in a quoted name (only \\\" and \\\\)",
                                  next);
        }
        if (is_control(c) && c != '\t')
            return bad_byte(lx, i);
        i++;
    }
    tok->kind = TOKEN_STRING;
    tok->length = i - lx->pos;
    CloudStatus status = check_length(lx, tok);
    if (status == CLOUD_OK)
        lx->pos = i;
    return status;
}

/* The token at lx->pos (blanks already skipped), in the ordinary or the name mode. */
static CloudStatus lex_token(Lexer *lx, Token *tok, int name_mode)
{
    memset(tok, 0, sizeof *tok);
    tok->offset = lx->pos;
    tok->line = lx->line;
    if (lx->pos >= lx->length) {
        tok->kind = TOKEN_EOF;
        return CLOUD_OK;
    }
    unsigned char c = byte_at(lx, lx->pos);
    if (c == '<') {
        tok->kind = TOKEN_LESS;
        tok->length = 1;
        lx->pos++;
        return CLOUD_OK;
    }
    if (c == '"')
        return lex_string(lx, tok);
    if (name_mode) {
        /* name = namechar {namechar} .  namechar: printable ASCII but '<' and '#' */
        size_t i = lx->pos;
        while (i < lx->length) {
            unsigned char b = byte_at(lx, i);
            if (is_space(b) || b == '<' || b == '#')
                break;
            if (is_control(b) || b >= 0x80)
                return bad_byte(lx, i);
            i++;
        }
        tok->kind = TOKEN_NAME;
        tok->length = i - lx->pos;
        CloudStatus status = check_length(lx, tok);
        if (status == CLOUD_OK)
            lx->pos = i;
        return status;
    }
    if (c == ',' || c == '>') {
        tok->kind = c == ',' ? TOKEN_COMMA : TOKEN_GREATER;
        tok->length = 1;
        lx->pos++;
        return CLOUD_OK;
    }
    if (is_letter(c)) {
        size_t i = lx->pos;
        while (is_letter(byte_at(lx, i)))
            i++;
        tok->kind = TOKEN_WORD;
        tok->length = i - lx->pos;
        CloudStatus status = check_length(lx, tok);
        if (status == CLOUD_OK)
            lx->pos = i;
        return status;
    }
    size_t s = lx->pos + ((c == '+' || c == '-') ? 1u : 0u);
    if (is_digit(byte_at(lx, s)) || (byte_at(lx, s) == '.' && is_digit(byte_at(lx, s + 1))))
        return lex_number(lx, tok);
    return bad_byte(lx, lx->pos);
}

CloudStatus lexer_peek(Lexer *lx, Token *tok)
{
    if (!lx->has_ahead) {
        skip_blank(lx);
        CloudStatus status = lex_token(lx, &lx->ahead, 0);
        if (status != CLOUD_OK)
            return status;
        lx->has_ahead = 1;
    }
    *tok = lx->ahead;
    return CLOUD_OK;
}

CloudStatus lexer_peek_name(Lexer *lx, Token *tok)
{
    if (lx->has_ahead) {
        if (lx->ahead.kind == TOKEN_NAME) {
            *tok = lx->ahead;
            return CLOUD_OK;
        }
        /* Read the peeked token again, as a name. */
        lx->pos = lx->ahead.offset;
        lx->line = lx->ahead.line;
        lx->has_ahead = 0;
    }
    skip_blank(lx);
    CloudStatus status = lex_token(lx, &lx->ahead, 1);
    if (status != CLOUD_OK)
        return status;
    lx->has_ahead = 1;
    *tok = lx->ahead;
    return CLOUD_OK;
}

void lexer_consume(Lexer *lx)
{
    lx->has_ahead = 0;
}

static int lower(unsigned char c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

static int word_matches(const Lexer *lx, const Token *tok, const char *word, size_t n)
{
    if (tok->kind != TOKEN_WORD || tok->length != n)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (lower((unsigned char)lx->text[tok->offset + i]) != (unsigned char)word[i])
            return 0;
    return 1;
}

int token_is_word(const Lexer *lx, const Token *tok, const char *word)
{
    return word_matches(lx, tok, word, strlen(word));
}

CloudStatus token_name_value(Lexer *lx, const Token *tok, char **out)
{
    *out = NULL;
    const char *s = lx->text + tok->offset;
    size_t n = tok->length;
    if (tok->kind == TOKEN_STRING) {
        s++;
        n -= 2;
    }
    char *value = malloc(n + 1);
    if (!value)
        return diag_set(lx->diag, CLOUD_ERR_NOMEM, lx->path, 0, 0, "out of memory");
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        if (tok->kind == TOKEN_STRING && s[i] == '\\')
            i++; /* the lexer let only \" and \\ through */
        value[k++] = s[i];
    }
    value[k] = '\0';
    *out = value;
    return CLOUD_OK;
}

/* ---- shared productions ---- */

CloudStatus lexer_accept_word(Lexer *lx, const char *word, int *matched)
{
    Token tok;
    *matched = 0;
    CloudStatus status = lexer_peek(lx, &tok);
    if (status != CLOUD_OK)
        return status;
    if (token_is_word(lx, &tok, word)) {
        lexer_consume(lx);
        *matched = 1;
    }
    return CLOUD_OK;
}

/* keyword = word {word} .  (the words of `keyword`, in order) */
CloudStatus lexer_expect_keyword(Lexer *lx, const char *keyword, const char *context, Token *first)
{
    const char *w = keyword;
    int index = 0;
    while (*w) {
        size_t n = strcspn(w, " ");
        Token tok;
        CloudStatus status = lexer_peek(lx, &tok);
        if (status != CLOUD_OK)
            return status;
        if (!word_matches(lx, &tok, w, n))
            return lexer_error_found(lx, &tok, "expected '%s'%s%s", keyword, *context ? " " : "",
                                     context);
        if (index == 0 && first)
            *first = tok;
        lexer_consume(lx);
        index++;
        w += n;
        while (*w == ' ')
            w++;
    }
    return CLOUD_OK;
}

CloudStatus lexer_expect_opening(Lexer *lx, const char *keyword, const char *format)
{
    CloudStatus status = lexer_expect_keyword(lx, keyword, "at the start of the file", NULL);
    if (status == CLOUD_OK || status == CLOUD_ERR_NOMEM)
        return status;
    /* One of ours with a typo begins with the keyword's first word: keep the echo. */
    Lexer probe;
    Diagnostic scratch;
    lexer_init(&probe, lx->path, lx->text, lx->length, &scratch);
    Token first;
    if (lexer_peek(&probe, &first) == CLOUD_OK &&
        word_matches(&probe, &first, keyword, strcspn(keyword, " ")))
        return status;
    /* Anything else may be any file a name pointed at: say what it is not, show none of it. */
    int line = lx->diag ? lx->diag->line : 1;
    int column = lx->diag ? lx->diag->column : 1;
    return diag_set(lx->diag, CLOUD_ERR_SYNTAX, lx->path, line, column,
                    "not a %s: it must begin with '%s'", format, keyword);
}

CloudStatus lexer_expect_number(Lexer *lx, const char *what, Token *tok)
{
    CloudStatus status = lexer_peek(lx, tok);
    if (status != CLOUD_OK)
        return status;
    if (tok->kind != TOKEN_NUMBER)
        return lexer_error_found(lx, tok, "expected a number for %s", what);
    lexer_consume(lx);
    return CLOUD_OK;
}

CloudStatus lexer_expect_integer(Lexer *lx, const char *what, Token *tok)
{
    CloudStatus status = lexer_peek(lx, tok);
    if (status != CLOUD_OK)
        return status;
    if (tok->kind != TOKEN_NUMBER || !tok->is_integer)
        return lexer_error_found(lx, tok, "expected an integer for %s", what);
    lexer_consume(lx);
    return CLOUD_OK;
}

/* Tripple = "<" number "," number "," number ">" .
 * (thesis: integers; both formats here take any number, see the grammars) */
CloudStatus lexer_expect_triple(Lexer *lx, const char *context, Triple *out)
{
    Token tok;
    CloudStatus status = lexer_peek(lx, &tok);
    if (status != CLOUD_OK)
        return status;
    if (tok.kind != TOKEN_LESS)
        return lexer_error_found(lx, &tok, "expected '<' %s", context);
    lexer_consume(lx);
    out->open = tok;
    for (int i = 0; i < 3; i++) {
        if (i > 0) {
            status = lexer_peek(lx, &tok);
            if (status != CLOUD_OK)
                return status;
            if (tok.kind != TOKEN_COMMA)
                return lexer_error_found(lx, &tok, "expected ',' between the triple's numbers");
            lexer_consume(lx);
        }
        status = lexer_peek(lx, &tok);
        if (status != CLOUD_OK)
            return status;
        if (tok.kind != TOKEN_NUMBER)
            return lexer_error_found(lx, &tok, "expected a number in the triple");
        lexer_consume(lx);
        out->part[i] = tok;
        out->v[i] = tok.number;
    }
    status = lexer_peek(lx, &tok);
    if (status != CLOUD_OK)
        return status;
    if (tok.kind != TOKEN_GREATER) {
        if (tok.line != out->open.line)
            return lexer_error_found(lx, &tok, "expected '>' to close the triple opened at line %d",
                                     out->open.line);
        return lexer_error_found(lx, &tok, "expected '>' to close the triple");
    }
    lexer_consume(lx);
    return CLOUD_OK;
}

CloudStatus lexer_bad_value(Lexer *lx, const Token *tok, const char *subject, const char *rule)
{
    char text[LEXER_FOUND_MAX + 4];
    token_text(lx, tok, text, sizeof text);
    return lexer_error_at(lx, CLOUD_ERR_VALUE, tok->offset, "%s must be %s, not %s", subject, rule, text);
}

CloudStatus lexer_check_world_triple(Lexer *lx, const Triple *t, const char *what)
{
    for (int a = 0; a < 3; a++)
        if (!(fabs(t->v[a]) <= CLOUD_WORLD_MAX))
            return lexer_error_at(lx, CLOUD_ERR_VALUE, t->part[a].offset,
                                  "%s must lie within -%g and %g in each component", what,
                                  CLOUD_WORLD_MAX, CLOUD_WORLD_MAX);
    return CLOUD_OK;
}

CloudStatus lexer_expect_radiance(Lexer *lx, const char *context, const char *what, double out[3])
{
    Triple t;
    CloudStatus status = lexer_expect_triple(lx, context, &t);
    if (status != CLOUD_OK)
        return status;
    for (int a = 0; a < 3; a++)
        if (!(t.v[a] >= 0.0 && t.v[a] <= CLOUD_WORLD_MAX))
            return lexer_bad_value(lx, &t.part[a], what, "between 0 and 1e9");
    memcpy(out, t.v, sizeof t.v);
    return CLOUD_OK;
}

int triple_is_zero(const Triple *t)
{
    return t->v[0] == 0.0 && t->v[1] == 0.0 && t->v[2] == 0.0;
}
