/* lexer.h — the one hand-written lexer both text formats share, and the few productions
 * they have in common (multi-word keywords, numbers, the triple).
 *
 * Lexical rules (grammars/cloud.ebnf and grammars/render.ebnf say the same in EBNF):
 *  - space, tab, CR and LF separate tokens; `#` starts a comment that runs to the end of the
 *    line and may hold any bytes;
 *  - a word is a run of ASCII letters; keywords are words compared case-insensitively, and
 *    a keyword of several words ("minimal coordinates") is that many word tokens with any
 *    whitespace, newlines and comments between them;
 *  - a number is  [sign] (digits ["." {digit}] | "." digits) [("e"|"E") [sign] digits];
 *    it is an integer when it has neither fraction nor exponent. A number stops before a
 *    letter, so "256x256" is the number 256, the word x and the number 256. Numbers must
 *    be finite doubles ("1e999" is refused);
 *  - punctuation: `<` `,` `>`;
 *  - a quoted name: `"` ... `"` on one line, with the escapes \" and \\;
 *  - a bare name, read only where the grammar asks for a name (lexer_peek_name): a run of
 *    bytes up to whitespace, `<`, `#` or the end;
 *  - any other byte is an error: NUL, control bytes and non-ASCII bytes are allowed only in
 *    comments (and non-ASCII in quoted names);
 *  - no token is longer than LEXER_MAX_TOKEN bytes.
 *
 * The lexer holds all its state in a Lexer (no globals). Errors go to the Diagnostic given
 * to lexer_init, positioned at the first byte of the offending token; every function that
 * can fail returns the CloudStatus it recorded. Tokens point into the caller's text, which
 * must outlive the lexer.
 */
#ifndef CLOUD_LEXER_H
#define CLOUD_LEXER_H

#include <stddef.h>

#include "diag.h"

enum {
    LEXER_MAX_TOKEN = 4096, /* bytes in one token, quotes included */
    LEXER_FOUND_MAX = 24    /* bytes of a token quoted in a message before "..." */
};

typedef enum TokenKind {
    TOKEN_EOF = 0,
    TOKEN_WORD,    /* ASCII letters */
    TOKEN_NUMBER,  /* `number` holds the value, `is_integer` its form */
    TOKEN_STRING,  /* a quoted name; the text includes the quotes */
    TOKEN_NAME,    /* a bare name (only from lexer_peek_name) */
    TOKEN_LESS,    /* < */
    TOKEN_COMMA,   /* , */
    TOKEN_GREATER  /* > */
} TokenKind;

typedef struct Token {
    TokenKind kind;
    size_t offset; /* of the first byte in the text */
    size_t length; /* bytes as written */
    int line;      /* 1-based */
    double number; /* TOKEN_NUMBER only: finite */
    int is_integer;
} Token;

typedef struct Lexer {
    const char *path; /* for messages; may be NULL */
    const char *text;
    size_t length;
    size_t pos;  /* next byte to read */
    int line;    /* line of `pos` */
    Diagnostic *diag;
    Token ahead; /* the peeked token when has_ahead */
    int has_ahead;
} Lexer;

void lexer_init(Lexer *lx, const char *path, const char *text, size_t length, Diagnostic *d);

/* The next token, without consuming it (a second peek returns the same token). */
CloudStatus lexer_peek(Lexer *lx, Token *tok);

/* Like lexer_peek where the grammar expects a name: the token is TOKEN_STRING, TOKEN_NAME,
 * TOKEN_LESS (a bare name cannot start with `<`) or TOKEN_EOF. A token already peeked in
 * the ordinary way is read again as a name. */
CloudStatus lexer_peek_name(Lexer *lx, Token *tok);

/* Consumes the peeked token. */
void lexer_consume(Lexer *lx);

/* Whether tok is the word `word` (lower case), compared case-insensitively. */
int token_is_word(const Lexer *lx, const Token *tok, const char *word);

/* "'text'" as written (long tokens cut to LEXER_FOUND_MAX bytes and "..."), or
 * "end of file"; into buf, always terminated. */
void token_describe(const Lexer *lx, const Token *tok, char *buf, size_t size);

/* The value of a TOKEN_STRING (escapes resolved) or TOKEN_NAME, newly allocated into *out.
 * CLOUD_ERR_NOMEM when out of memory. */
CloudStatus token_name_value(Lexer *lx, const Token *tok, char **out);

/* Records an error at a byte offset; returns status. */
CloudStatus lexer_error_at(Lexer *lx, CloudStatus status, size_t offset, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* Records the syntax error "<format...>, found <tok>" at tok; returns CLOUD_ERR_SYNTAX. */
CloudStatus lexer_error_found(Lexer *lx, const Token *tok, const char *format, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* If the next token is the word `word`, consumes it and sets *matched (else *matched = 0,
 * nothing consumed). Fails only on a lexical error. */
CloudStatus lexer_accept_word(Lexer *lx, const char *word, int *matched);

/* Reads the keyword `keyword` (lower-case words separated by single spaces). A mismatch
 * is "expected '<keyword>' <context>, found ..." at the first word that differs.
 * first (may be NULL) receives the keyword's first token. */
CloudStatus lexer_expect_keyword(Lexer *lx, const char *keyword, const char *context, Token *first);

/* number / integer — a number token for `what` ("expected a number for <what>, found ...",
 * "expected an integer for <what>, found ..."). */
/* The keyword a format opens with. A file that does not begin with its first word is
 * not one of ours with a typo: the error says it is not a `format` and echoes none of it
 * (docs/internals.md, "Files we read"). */
CloudStatus lexer_expect_opening(Lexer *lx, const char *keyword, const char *format);

CloudStatus lexer_expect_number(Lexer *lx, const char *what, Token *tok);
CloudStatus lexer_expect_integer(Lexer *lx, const char *what, Token *tok);

/* A parsed triple: its numbers, the tokens they came from (for positioned messages) and
 * the `<` that opened it. */
typedef struct Triple {
    double v[3];
    Token part[3];
    Token open;
} Triple;

/* Tripple = "<" number "," number "," number ">" .
 * `context` completes "expected '<' <context>, found ...", e.g. "after 'observer'". */
CloudStatus lexer_expect_triple(Lexer *lx, const char *context, Triple *out);

/* Whether a triple is (0,0,0). */
int triple_is_zero(const Triple *t);

/* "<subject> must be <rule>, not <the token as written>", a value error at tok: every
 * parser's message for a value out of its range. */
CloudStatus lexer_bad_value(Lexer *lx, const Token *tok, const char *subject, const char *rule);

/* A position (or size) in world units: each component within ±CLOUD_WORLD_MAX
 * (cloud_limits.h), else a value error at the first that is not. */
CloudStatus lexer_check_world_triple(Lexer *lx, const Triple *t, const char *what);

/* A radiance or an RGB factor, `context` as for lexer_expect_triple: a triple whose
 * components are all 0 or more and within CLOUD_WORLD_MAX, else a value error at the first
 * that is not ("<what> must be between 0 and 1e9"). */
CloudStatus lexer_expect_radiance(Lexer *lx, const char *context, const char *what, double out[3]);

/* The token's text as written, cut like token_describe but without quotes, for
 * value messages ("... must be positive, not -2"). */
void token_text(const Lexer *lx, const Token *tok, char *buf, size_t size);

#endif
